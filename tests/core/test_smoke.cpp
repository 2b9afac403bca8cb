#include "talus_include.hpp"

#include <doctest/doctest.h>

using namespace talus;
using model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;

TEST_CASE("head-on collision of two equal discs conserves momentum") {
    simulation<space2, model, integrate::gear<>, boundary::open, drive::none> sim(
        {material{"glass", 5e6, 0.45, 2500}}, pair_table<model::pair_parameters>(1));
    const body_model b;
    sim.particles().add(Eigen::Vector2d(0, 0), 0.005, 2500, 0, b, Eigen::Vector2d(0.5, 0));
    sim.particles().add(Eigen::Vector2d(0.0101, 0), 0.005, 2500, 0, b, Eigen::Vector2d(-0.5, 0));
    sim.gravity().setZero();
    sim.initialize(1e-6);
    sim.run(20000);
    const auto& p = sim.particles();
    CHECK(p.velocity[0].x() + p.velocity[1].x() == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(p.velocity[0].x() < 0.0);
}
