// intruder::measure_wake (the empty area behind the intruder and the speed of the discs under it)
// against areas known exactly, and its grid error shrinking with the resolution.
#include "intruder_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace talus;
using namespace talus::intruder;
using V = Eigen::Vector2d;
constexpr double pi = std::numbers::pi;

namespace {
constexpr double R = 0.03, L = 0.06;
const body_model disc_body{};

/// The intruder alone at (0.5, 0.5).
particle_set<space2> intruder_alone() {
    particle_set<space2> p;
    p.add(V(0.5, 0.5), R, 1000, 1, disc_body);
    return p;
}
/// Region behind the intruder: the (R + L) x 2R band minus half the intruder.
constexpr double region_area = (R + L) * 2 * R - 0.5 * pi * R * R;
}  // namespace

TEST_CASE("wake: an empty wake is all void, its area that of the band minus half the intruder") {
    const auto p = intruder_alone();
    for (const double direction : {1.0, -1.0, 0.0}) {
        const auto m = measure_wake(p, 0, direction, {L, 2.5e-4, 0.02});
        CHECK(m.region_area == doctest::Approx(region_area).epsilon(3e-3));
        CHECK(m.void_fraction == 1.0);
        CHECK(m.base_discs == 0);
    }
}

TEST_CASE("wake: a disc behind the intruder fills its own area, one ahead of it counts for nothing") {
    auto p = intruder_alone();
    const double r = 0.005;
    p.add(V(0.5 - R - 0.02, 0.505), r, 2500, 0, disc_body);  // behind when moving right
    const auto behind = measure_wake(p, 0, +1.0, {L, 2.5e-4, 0.02});
    CHECK(behind.region_area - behind.void_area == doctest::Approx(pi * r * r).epsilon(0.02));
    const auto ahead = measure_wake(p, 0, -1.0, {L, 2.5e-4, 0.02});  // moving left: the wake is on the right
    CHECK(ahead.void_fraction == 1.0);
    // Half a disc sticking out of the band counts half.
    p.add(V(0.5 - R - 0.045, 0.5 + R), r, 2500, 0, disc_body);
    const auto half = measure_wake(p, 0, +1.0, {L, 2.5e-4, 0.02});
    CHECK(half.region_area - half.void_area == doctest::Approx(1.5 * pi * r * r).epsilon(0.02));
}

TEST_CASE("wake: the grid error shrinks with the resolution") {
    // Mean error over discs at 16 sub-cell offsets: a cell-counting error is at most about the
    // perimeter x h / 2 and falls as the grid is refined.
    const double r = 0.0043;
    const double perimeter = 2 * (R + L) + 2 * R + pi * R + 2 * pi * r;
    std::vector<double> mean_error;
    for (const double h : {2e-3, 1e-3, 5e-4, 2.5e-4}) {
        double sum = 0.0;
        for (int k = 0; k < 16; ++k) {
            auto p = intruder_alone();
            p.add(V(0.5 - R - 0.011 - 1.37e-4 * k, 0.4913 + 0.91e-4 * k), r, 2500, 0, disc_body);
            const auto m = measure_wake(p, 0, +1.0, {L, h, 0.02});
            const double error =
                std::abs(m.region_area - m.void_area - pi * r * r) + std::abs(m.region_area - region_area);
            CHECK(error < 0.5 * perimeter * h);
            sum += error;
        }
        mean_error.push_back(sum / 16);
    }
    MESSAGE("mean area errors [m^2] at h = 2, 1, 0.5, 0.25 mm: " << mean_error[0] << ", " << mean_error[1] << ", "
                                                                 << mean_error[2] << ", " << mean_error[3]);
    CHECK(mean_error[3] < mean_error[0] / 4);  // first order at least
    CHECK(mean_error[2] < mean_error[0]);
    CHECK(mean_error[3] < 1e-3 * region_area);
}

TEST_CASE("wake: the base speed is the rms speed of the discs just under the intruder") {
    auto p = intruder_alone();
    const auto a = p.add(V(0.49, 0.5 - R - 0.005), 0.005, 2500, 0, disc_body);
    const auto b = p.add(V(0.53, 0.5 - R - 0.01), 0.005, 2500, 0, disc_body);
    p.add(V(0.5, 0.5 - R - 0.05), 0.005, 2500, 0, disc_body);   // too deep
    p.add(V(0.5, 0.5 + R + 0.005), 0.005, 2500, 0, disc_body);  // above
    p.velocity[a] = V(3, 4);
    p.velocity[b] = V(0, 1);
    const auto m = measure_wake(p, 0, 1.0, {L, 1e-3, 0.02});
    CHECK(m.base_discs == 2);
    CHECK(m.base_speed == doctest::Approx(std::sqrt((25.0 + 1.0) / 2)));
}

TEST_CASE("wake: the region ends at the walls") {
    const auto p = intruder_alone();
    wake_spec spec{L, 2.5e-4, 0.02};
    spec.left = 0.5 - R - 0.5 * L;  // a wall halfway along the wake
    const auto m = measure_wake(p, 0, +1.0, spec);
    CHECK(m.region_area == doctest::Approx(region_area - 0.5 * L * 2 * R).epsilon(3e-3));
    CHECK(m.void_fraction == 1.0);
    spec.left = 0.6;
    CHECK_THROWS_AS(measure_wake(p, 0, +1.0, spec), invalid_parameter);
}

TEST_CASE("wake: bad arguments name the parameter") {
    const auto p = intruder_alone();
    CHECK_THROWS_WITH_AS(measure_wake(p, 0, 1.0, {0.0, 1e-3, 0.02}), doctest::Contains("wake length"),
                         invalid_parameter);
    CHECK_THROWS_WITH_AS(measure_wake(p, 0, 1.0, {L, -1.0, 0.02}), doctest::Contains("wake resolution"),
                         invalid_parameter);
    CHECK_THROWS_WITH_AS(measure_wake(p, 0, 1.0, {L, 1e-9, 0.02}), doctest::Contains("wake resolution"),
                         invalid_parameter);
    CHECK_THROWS_AS(measure_wake(p, 3, 1.0), invalid_parameter);
}
