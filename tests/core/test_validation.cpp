// Validation of the physical constants: the shared range checks (require_in_interval and
// require_integer_in_range, core/error.hpp) and material::validate (core/material.hpp, also run by
// simulation::initialize) refuse non-positive or non-finite moduli and densities and Poisson
// ratios outside (-1, 0.5), with one message naming the parameter and the value as given; the
// boundaries' neighbours pass. The paper's constants: intruder/test_constants.cpp.
#include "refusal.hpp"
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <limits>
#include <string>
#include <vector>

using namespace talus;
using talus_test::inf;
using talus_test::not_a_number;
using talus_test::refusal;

namespace {

using paper_contact = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using small_sim = simulation<space2, paper_contact, integrate::gear<>, boundary::box_walls, drive::none>;

}  // namespace

TEST_CASE(
    "require_in_interval: each end open or closed as asked, NaN never inside, the interval and value in the message") {
    using ends = interval_ends;
    const auto message = [](double value, ends e) {
        return refusal([&] { require_in_interval("x", value, -1.0, 0.5, e); });
    };
    // The ends themselves: in exactly when that end is closed.
    CHECK(message(-1.0, ends::open).second == "x: must lie in (-1, 0.5), got -1");
    CHECK(message(0.5, ends::open).second == "x: must lie in (-1, 0.5), got 0.5");
    CHECK(message(-1.0, ends::closed).first.empty());
    CHECK(message(0.5, ends::closed).first.empty());
    CHECK(message(-1.0, ends::closed_open).first.empty());
    CHECK(message(0.5, ends::closed_open).second == "x: must lie in [-1, 0.5), got 0.5");
    CHECK(message(-1.0, ends::open_closed).second == "x: must lie in (-1, 0.5], got -1");
    CHECK(message(0.5, ends::open_closed).first.empty());
    for (ends e : {ends::open, ends::closed, ends::closed_open, ends::open_closed}) {
        CAPTURE(static_cast<int>(e));
        CHECK(message(0.0, e).first.empty());
        CHECK(message(0.75, e).first == "x");
        CHECK(message(-inf, e).first == "x");
        CHECK(message(not_a_number, e).second.ends_with("got nan"));
    }
}

TEST_CASE("require_integer_in_range: both ends included, the range and the value in the message") {
    const auto message = [](long long value) {
        return refusal([&] { require_integer_in_range("threads", value, 1, 1024); });
    };
    CHECK(message(1).first.empty());
    CHECK(message(1024).first.empty());
    CHECK(message(0).second == "threads: must lie in 1..1024, got 0");
    CHECK(message(1025).second == "threads: must lie in 1..1024, got 1025");
    CHECK(message(-5).second == "threads: must lie in 1..1024, got -5");
}

TEST_CASE("material::validate: modulus and density must be positive and finite") {
    const material glass{"glass", 5e6, 0.45, 2500};
    CHECK_NOTHROW(glass.validate());
    for (double bad : {0.0, -5e6, not_a_number, inf}) {
        CAPTURE(bad);
        material m = glass;
        m.young_modulus = bad;
        CHECK_THROWS_WITH_AS(m.validate(),
                             doctest::Contains("material 'glass' young_modulus: must be positive and finite"),
                             invalid_parameter);
        CHECK(refusal([&] { m.validate(); }).first == "material 'glass' young_modulus");
        m = glass;
        m.density = bad;
        CHECK_THROWS_WITH_AS(m.validate(), doctest::Contains("material 'glass' density: must be positive and finite"),
                             invalid_parameter);
        CHECK(refusal([&] { m.validate(); }).first == "material 'glass' density");
    }
    material unnamed = glass;
    unnamed.name.clear();
    unnamed.density = -1.0;
    CHECK_THROWS_WITH_AS(unnamed.validate(), doctest::Contains("material density: must be positive and finite, got -1"),
                         invalid_parameter);
}

TEST_CASE("material::validate: the Poisson ratio must lie in the open interval (-1, 0.5)") {
    material m{"glass", 5e6, 0.45, 2500};
    for (double bad : {0.5, -1.0, 0.75, -2.0, not_a_number}) {
        CAPTURE(bad);
        m.poisson_ratio = bad;
        CHECK_THROWS_WITH_AS(m.validate(), doctest::Contains("material 'glass' poisson_ratio: must lie in (-1, 0.5)"),
                             invalid_parameter);
    }
    m.poisson_ratio = 0.5;
    CHECK(refusal([&] { m.validate(); }).second == "material 'glass' poisson_ratio: must lie in (-1, 0.5), got 0.5");
    m.poisson_ratio = -1.0;
    CHECK(refusal([&] { m.validate(); }).second == "material 'glass' poisson_ratio: must lie in (-1, 0.5), got -1");
    for (double good : {0.4999, -0.9999, 0.0}) {
        CAPTURE(good);
        m.poisson_ratio = good;
        CHECK_NOTHROW(m.validate());
    }
}

TEST_CASE("simulation::initialize refuses an invalid material") {
    pair_table<small_sim::pair_parameters> table(2, small_sim::pair_parameters{{1.5e-6}, {10.0, 0.3}});
    const std::vector<material> good{{"glass", 5e6, 0.45, 2500}, {"wall", 5e6, 0.45, 2500}};
    const auto initialized = [&](const std::vector<material>& mats) {
        small_sim sim(mats, table, boundary::box_walls(0.0, 0.5, 0.0, 1));
        sim.particles().add(Eigen::Vector2d(0.1, 0.01), 0.005, 2500, 0, body_model{});
        sim.initialize(1e-6);
    };
    CHECK_NOTHROW(initialized(good));
    auto bad = good;
    bad[1].poisson_ratio = 0.5;
    CHECK_THROWS_WITH_AS(initialized(bad), doctest::Contains("material 'wall' poisson_ratio: must lie in (-1, 0.5)"),
                         invalid_parameter);
    bad = good;
    bad[0].young_modulus = 0.0;
    CHECK_THROWS_WITH_AS(initialized(bad), doctest::Contains("material 'glass' young_modulus: must be positive"),
                         invalid_parameter);
    bad = good;
    bad[0].density = -2500.0;
    CHECK_THROWS_WITH_AS(initialized(bad), doctest::Contains("material 'glass' density: must be positive"),
                         invalid_parameter);
}
