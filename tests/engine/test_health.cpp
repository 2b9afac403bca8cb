// Blow-up detection: simulation::check_health() and the periodic check in step() name the step,
// the time, the particle (id and index) and what is wrong.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace talus;

namespace {

using hertz_coulomb = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using column_sim = simulation<space2, hertz_coulomb, integrate::gear<>, boundary::box_walls, drive::none>;

/// A column of `rows` x 6 touching discs on the floor; particle ids are 1000 + index so that
/// messages can be seen to name both.
column_sim make_column(int rows) {
    column_sim sim({material{"glass", 5e6, 0.45, 2500}},
                   pair_table<hertz_coulomb::pair_parameters>(1, {{1.5e-6}, {1.0, 0.3}}),
                   boundary::box_walls(0.0, 0.06, 0.0));
    const double r = 0.005;
    for (int row = 0; row < rows; ++row)
        for (int col = 0; col < 6; ++col)
            sim.particles().add(Eigen::Vector2d((2 * col + 1) * r, (2 * row + 1) * r * 0.999), r, 2500, 0,
                                body_model{});
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
        sim.particles().id[i] = static_cast<std::uint32_t>(1000 + i);
    return sim;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("health: a sound run passes the default check, the default is every 100 steps, bound 0.5 r") {
    column_sim sim = make_column(5);
    CHECK(sim.health_check_interval() == 100);
    CHECK(sim.max_overlap_fraction() == 0.5);
    sim.initialize(1e-6);
    CHECK_NOTHROW(sim.run(3000));
    CHECK(sim.health_problem().empty());
    CHECK(sim.touching_pairs() > 30);
}

TEST_CASE("health: a NaN velocity is found on demand, naming step, time, particle id and index") {
    column_sim sim = make_column(3);
    sim.initialize(1e-6);
    sim.run(20);
    sim.particles().velocity[7].y() = std::numeric_limits<double>::quiet_NaN();
    const std::string problem = sim.health_problem();
    CAPTURE(problem);
    CHECK(contains(problem, "step 20 (t = 2e-05 s)"));
    CHECK(contains(problem, "particle id 1007 (index 7)"));
    CHECK(contains(problem, "non-finite velocity"));
    CHECK_THROWS_AS(sim.check_health(), simulation_failure);
}

TEST_CASE("health: a NaN that enters the integrated state stops step() at the next check") {
    column_sim sim = make_column(3);
    sim.set_health_check(1);
    // The disc above the column touches nothing: only its own state turns NaN in the first step.
    const std::size_t lone = sim.particles().add(Eigen::Vector2d(0.03, 0.05), 0.005, 2500, 0, body_model{});
    sim.particles().id[lone] = 77;
    sim.particles().angular_velocity[lone] = std::numeric_limits<double>::quiet_NaN();
    sim.initialize(1e-6);
    try {
        sim.step();
        FAIL("no simulation_failure");
    } catch (const simulation_failure& e) {
        const std::string message = e.what();
        CAPTURE(message);
        CHECK(contains(message, "step 1 "));
        CHECK(contains(message, "particle id 77 (index " + std::to_string(lone) + ")"));
        CHECK(contains(message, "non-finite angle"));
        CHECK(!contains(message, "\n"));
    }
    // Switched off, the same run goes on silently (what the check protects against).
    column_sim unchecked = make_column(3);
    unchecked.set_health_check(0);
    unchecked.particles().add(Eigen::Vector2d(0.03, 0.05), 0.005, 2500, 0, body_model{});
    unchecked.particles().angular_velocity.back() = std::numeric_limits<double>::quiet_NaN();
    unchecked.initialize(1e-6);
    CHECK_NOTHROW(unchecked.run(200));
    CHECK(std::isnan(unchecked.particles().angle.back()));
}

TEST_CASE("health: a huge time step blows up and is stopped with a diagnostic") {
    // The loaded contacts of the column oscillate at omega ~ 1.8e3 1/s (linearised Hertz under
    // the weight of the discs above): Gear is unstable far beyond omega dt ~ 1.
    for (double dt : {5e-4, 1e-3, 1e-2}) {
        CAPTURE(dt);
        column_sim sim = make_column(5);
        sim.set_health_check(10);
        sim.initialize(dt);
        std::string message;
        std::uint64_t steps = 0;
        try {
            for (; steps < 2000; ++steps) sim.step();
        } catch (const simulation_failure& e) {
            message = e.what();
        }
        CAPTURE(message);
        REQUIRE(!message.empty());
        CHECK((steps + 1) % 10 == 0);  // found at a check
        CHECK(contains(message, "step " + std::to_string(steps + 1) + " "));
        CHECK(contains(message, "particle id 10"));
        CHECK((contains(message, "overlaps") || contains(message, "non-finite") || contains(message, "per step")));
        MESSAGE("dt = " << dt << " s: " << message);
    }
    // A sound step for the same column passes.
    column_sim sim = make_column(5);
    sim.set_health_check(10);
    sim.initialize(1e-5);
    CHECK_NOTHROW(sim.run(2000));
}

TEST_CASE("health: overlaps beyond the bound, pair and wall") {
    column_sim sim({material{"glass", 5e6, 0.45, 2500}}, pair_table<hertz_coulomb::pair_parameters>(1),
                   boundary::box_walls(0.0, 0.1, 0.0));
    sim.gravity().setZero();
    auto& p = sim.particles();
    p.add(Eigen::Vector2d(0.05, 0.05), 0.01, 2500, 0, body_model{});    // index 0, large
    p.add(Eigen::Vector2d(0.065, 0.05), 0.008, 2500, 0, body_model{});  // index 1: overlap 3e-3 = 0.375 r
    sim.initialize(1e-7);
    CHECK(sim.health_problem().empty());
    p.position[1].x() = 0.0625;  // overlap 5.5e-3 = 0.69 of the smaller radius 8e-3
    const std::string problem = sim.health_problem();
    CAPTURE(problem);
    CHECK(contains(problem, "particle id 1 (index 1) overlaps particle id 0 (index 0) by 0.0055 m"));
    CHECK(contains(problem, "more than 0.5 of its radius 0.008 m"));
    sim.set_health_check(100, 0.75);
    CHECK(sim.health_problem().empty());
    p.position[0].y() = 0.004;  // 6e-3 into the floor, 0.6 of its radius
    sim.set_health_check(100, 0.5);
    CHECK(contains(sim.health_problem(), "particle id 0 (index 0) overlaps wall 2 by 0.006 m"));
    CHECK_THROWS_AS(sim.set_health_check(10, 0.0), invalid_parameter);
}
