// intruder::constants::validate (intruder/system.hpp, also run by intruder::make_simulation)
// refuses non-positive or non-finite moduli, densities and gravity, negative or non-finite
// friction and Poisson ratios outside (-1, 0.5), with one message naming the parameter and the
// value as given; the boundaries' neighbours pass.
#include "intruder_include.hpp"
#include "refusal.hpp"

#include <doctest/doctest.h>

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
