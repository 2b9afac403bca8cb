// intruder::constants::validate (intruder/system.hpp, also run by intruder::make_simulation)
// refuses non-positive or non-finite moduli, densities and gravity, negative or non-finite
// friction and Poisson ratios outside (-1, 0.5), with one message naming the parameter and the
// value as given; the boundaries' neighbours pass. Also the intruder's own Young's modulus (its
// contacts' E*, the bed preparation's steps) and the ensemble kick of a settled bed.
#include "intruder_include.hpp"
#include "refusal.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace talus;
using talus_test::inf;
using talus_test::not_a_number;
using talus_test::refusal;

TEST_CASE(
    "intruder::constants::validate: moduli, densities, friction, gravity and the Poisson ratio, each refusal naming the value") {
    const intruder::constants paper;
    CHECK_NOTHROW(paper.validate());
    struct bad_case {
        const char* parameter;
        void (*spoil)(intruder::constants&);
        const char* problem;
    };
    const std::vector<bad_case> cases{
        {"young modulus", [](intruder::constants& p) { p.young_modulus = 0.0; }, "must be positive and finite, got 0"},
        {"young modulus", [](intruder::constants& p) { p.young_modulus = -5e6; },
         "must be positive and finite, got -5e+06"},
        {"young modulus", [](intruder::constants& p) { p.young_modulus = not_a_number; },
         "must be positive and finite, got nan"},
        {"young modulus", [](intruder::constants& p) { p.young_modulus = -inf; },
         "must be positive and finite, got -inf"},
        {"bed density", [](intruder::constants& p) { p.bed_density = 0.0; }, "must be positive and finite, got 0"},
        {"bed density", [](intruder::constants& p) { p.bed_density = -2500.0; },
         "must be positive and finite, got -2500"},
        {"intruder density", [](intruder::constants& p) { p.intruder_density = 0.0; },
         "must be positive and finite, got 0"},
        {"intruder density", [](intruder::constants& p) { p.intruder_density = -1.0; },
         "must be positive and finite, got -1"},
        {"poisson ratio", [](intruder::constants& p) { p.poisson_ratio = 0.5; }, "must lie in (-1, 0.5), got 0.5"},
        {"poisson ratio", [](intruder::constants& p) { p.poisson_ratio = -1.0; }, "must lie in (-1, 0.5), got -1"},
        {"diameter spread", [](intruder::constants& p) { p.diameter_spread = 1.0; }, "must lie in [0, 1), got 1"},
        {"diameter spread", [](intruder::constants& p) { p.diameter_spread = -0.01; }, "must lie in [0, 1), got -0.01"},
        // The value exactly as given (shortest round-trip text), not rounded to six decimals.
        {"bed friction", [](intruder::constants& p) { p.friction_bed = -0.3; },
         "must be finite and not negative, got -0.3"},
        {"wall friction", [](intruder::constants& p) { p.friction_wall = inf; },
         "must be finite and not negative, got inf"},
        {"gravity", [](intruder::constants& p) { p.gravity = -1e-9; }, "must be positive and finite, got -1e-09"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.parameter);
        CAPTURE(c.problem);
        intruder::constants p;
        c.spoil(p);
        const auto [parameter, message] = refusal([&] { p.validate(); });
        CHECK(parameter == c.parameter);
        CHECK(message == std::string(c.parameter) + ": " + c.problem);
        // make_simulation validates too: no simulation is built from bad constants.
        const std::string expected = std::string(c.parameter) + ": " + c.problem;
        CHECK_THROWS_WITH_AS(intruder::make_simulation<intruder::paper_simulation>(p, 0.2),
                             doctest::Contains(expected.c_str()), invalid_parameter);
    }
    intruder::constants edge;
    edge.poisson_ratio = 0.4999;
    CHECK_NOTHROW(edge.validate());
    edge.poisson_ratio = -0.9999;
    CHECK_NOTHROW(edge.validate());
}

TEST_CASE("intruder::constants: the intruder's own Young's modulus, its contacts' E* and the bed preparation's steps") {
    intruder::constants ph;
    CHECK(ph.intruder_modulus() == ph.young_modulus);
    CHECK(ph.materials()[intruder::intruder_material].young_modulus == 5e6);
    CHECK(ph.stiffest_pair_modulus() == 5e6);  // exactly: the paper's bed keeps its preparation's steps
    ph.intruder_young_modulus = 5e6;
    CHECK(ph.stiffest_pair_modulus() == 5e6);
    ph.intruder_young_modulus = 1e6;  // a softer intruder: the bed's pairs are the stiffest
    CHECK(ph.stiffest_pair_modulus() == 5e6);

    ph.intruder_young_modulus = 7e10;
    const auto m = ph.materials();
    CHECK(m[intruder::intruder_material].young_modulus == 7e10);
    CHECK(m[intruder::bed_material].young_modulus == 5e6);
    CHECK(m[intruder::wall_material].young_modulus == 5e6);
    // Like materials: E* = E / (2 (1 - nu^2)); the intruder-bed pair's E* is that of a like pair of
    // E = 2 E1 E2 / (E1 + E2) (equal nu), just under twice the bed's.
    CHECK(ph.stiffest_pair_modulus() == doctest::Approx(2.0 * 5e6 * 7e10 / (5e6 + 7e10)).epsilon(1e-14));
    intruder::bed_spec paper, stiff;
    stiff.scale_to_young_modulus(ph.stiffest_pair_modulus());
    CHECK(stiff.relax_dt / paper.relax_dt == doctest::Approx(std::pow(5e6 / ph.stiffest_pair_modulus(), 0.4)));

    for (double bad : {0.0, -1.0, not_a_number, inf}) {
        CAPTURE(bad);
        ph.intruder_young_modulus = bad;
        const auto [parameter, message] = refusal([&] { ph.validate(); });
        CHECK(parameter == "intruder young modulus");
        CHECK(message.rfind("intruder young modulus: must be positive and finite, got ", 0) == 0);
    }
}

TEST_CASE("intruder::kick_bed_discs: seed k >= 1 kicks every bed disc within --kick, the intruder never, seed 0 none") {
    intruder::bed b;
    for (int i = 0; i < 50; ++i)
        b.particles.add(Eigen::Vector2d(0.01 * i, 0.0), 0.005, 2500.0, intruder::bed_material, body_model{});
    b.intruder = 7;
    auto kicked = b;
    intruder::kick_bed_discs(kicked, 0, 0.01);
    CHECK(kicked.particles.velocity == b.particles.velocity);
    intruder::kick_bed_discs(kicked, 3, 0.0);
    CHECK(kicked.particles.velocity == b.particles.velocity);
    intruder::kick_bed_discs(kicked, 3, 0.01);
    double largest = 0.0;
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        largest = std::max(largest, kicked.particles.velocity[i].norm());
        if (i == b.intruder) CHECK(kicked.particles.velocity[i].norm() == 0.0);
        else CHECK(kicked.particles.velocity[i].norm() > 0.0);
    }
    CHECK(largest <= 0.01);
    CHECK(largest > 0.005);  // uniform in the disc: 50 draws all inside half its radius has odds 4^-49
    auto again = b, other = b;
    intruder::kick_bed_discs(again, 3, 0.01);
    intruder::kick_bed_discs(other, 4, 0.01);
    CHECK(again.particles.velocity == kicked.particles.velocity);  // the same seed, the same bits
    CHECK(other.particles.velocity != kicked.particles.velocity);
    CHECK_THROWS_AS(intruder::kick_bed_discs(again, 1, -0.01), invalid_parameter);
}
