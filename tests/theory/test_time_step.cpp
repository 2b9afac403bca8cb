// theory/time_step.hpp: dt against the Hertz contact time (refused, with the recommended dt) and
// against the integrator's stability limit under the viscous tangential force (warned about).
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <string>

using namespace talus;

namespace {

using hertz_coulomb = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using linear_strack = contact::model<contact::linear_spring_dashpot, contact::cundall_strack>;

template <class Integrator, class Contact = hertz_coulomb>
using bed_sim = simulation<space2, Contact, Integrator, boundary::box_walls, drive::none>;

/// The paper's materials and laws: bed discs 0.8 d .. 1.2 d (d = 1 cm), a 6 d intruder, walls.
template <class Sim>
Sim paper_bed() {
    const std::vector<material> mats{
        {"glass", 5e6, 0.45, 2500}, {"hollow glass", 5e6, 0.45, 1000}, {"wall", 5e6, 0.45, 2500}};
    typename Sim::pair_parameters pp{};
    if constexpr (std::is_same_v<typename Sim::contact_type, hertz_coulomb>) pp = {{1.5e-6}, {10.0, 0.3}};
    pair_table<typename Sim::pair_parameters> table(3, pp);
    Sim sim(mats, table, boundary::box_walls(0.0, 0.5, 0.0, 2));
    const body_model sphere;
    for (int k = 0; k < 5; ++k)
        sim.particles().add(Eigen::Vector2d(0.02 * (k + 1), 0.01), 0.004 + 0.001 * k, 2500, 0, sphere);
    sim.particles().add(Eigen::Vector2d(0.3, 0.05), 0.03, 1000, 1, sphere);
    return sim;
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("time step: the shortest contact is between the smallest discs, dt above t_c / 50 is refused") {
    const auto sim = paper_bed<bed_sim<integrate::gear<>>>();
    const auto report = theory::assess_time_step(sim, 1e-6, 4.0);
    // docs/model.md: two 0.8 d discs at 4 m/s touch for 0.773 ms. Independently: the reference
    // integration for that pair.
    const material glass{"glass", 5e6, 0.45, 2500};
    const double m = 4.0 / 3.0 * std::numbers::pi * 0.004 * 0.004 * 0.004 * 2500;
    const double tc =
        theory::viscoelastic_collision(1.5e-6, theory::pair_contact(glass, 0.004, m, glass, 0.004, m), 4.0)
            .contact_time;
    CHECK(tc == doctest::Approx(7.73e-4).epsilon(1e-3));
    CHECK(report.contact_time == doctest::Approx(tc).epsilon(1e-12));
    CHECK(report.recommended_dt == doctest::Approx(tc / 50).epsilon(1e-12));
    CHECK_FALSE(report.too_large());
    CHECK_NOTHROW(theory::require_time_step(report));
    // Faster impacts shorten the contact (t_c ~ v^{-1/5}).
    CHECK(theory::assess_time_step(sim, 1e-6, 8.0).contact_time ==
          doctest::Approx(tc * std::pow(0.5, 0.2)).epsilon(0.01));

    const auto coarse = theory::assess_time_step(sim, 2e-5, 4.0);
    CHECK(coarse.too_large());
    try {
        theory::require_time_step(coarse);
        FAIL("dt = 2e-5 s accepted");
    } catch (const invalid_parameter& e) {
        const std::string message = e.what();
        CAPTURE(message);
        CHECK(e.parameter() == "dt");
        CHECK(contains(message, "recommended dt <= 1.55e-05 s"));
        CHECK(contains(message, "t_c = 0.000773 s"));
        CHECK(contains(message, "38.6 steps, fewer than 50"));
    }
    CHECK_FALSE(theory::assess_time_step(sim, 1.5e-5, 4.0).too_large());
}

TEST_CASE("time step: the linear law's contact time (independent of speed)") {
    auto sim = paper_bed<bed_sim<integrate::gear<>, linear_strack>>();
    const auto report = theory::assess_time_step(sim, 1e-6, 1.0);
    const double m = sim.particles().mass[0];
    const auto exact = theory::linear_dashpot_collision(m / 2, {}, 1.0);
    CHECK(report.contact_time == doctest::Approx(exact.contact_time).epsilon(1e-12));
    CHECK(theory::assess_time_step(sim, 1e-6, 5.0).contact_time == report.contact_time);
}

TEST_CASE("time step: Gear's stability limit under the paper's gamma_t = 10 N s/m is warned about") {
    const auto sim = paper_bed<bed_sim<integrate::gear<>>>();
    const auto report = theory::assess_time_step(sim, 1e-6, 4.0);
    // lambda = 2 z gamma_t r^2 / I = 5 z gamma_t / m for spheres; the smallest disc r = 4 mm.
    const double m = 4.0 / 3.0 * std::numbers::pi * 0.004 * 0.004 * 0.004 * 2500;
    CHECK(report.damping_rate == doctest::Approx(5 * 4 * 10.0 / m).epsilon(1e-12));
    CHECK(report.damping_limit_dt == doctest::Approx(0.164 * m / 200.0).epsilon(1e-12));
    CHECK(report.damping_limit_dt == doctest::Approx(5.5e-7).epsilon(0.01));  // tests/integrate/test_gear.cpp
    CHECK(report.beyond_damping_limit());
    const std::string warning = report.warning();
    CAPTURE(warning);
    CHECK(
        contains(warning, "gear6 is unstable under the viscous tangential force for dt >= 0.164 / lambda = 5.5e-07 s"));
    CHECK(contains(warning, "lambda = 2 z gamma_t r^2 / I = 2.98e+05 1/s (z = 4 loaded contacts, gamma_t = 10 N s/m"));
    CHECK_FALSE(theory::assess_time_step(sim, 5e-7, 4.0).beyond_damping_limit());
    // RK4's limit is 17 times wider; velocity Verlet's 12 times.
    CHECK_FALSE(
        theory::assess_time_step(paper_bed<bed_sim<integrate::odeint_rk4>>(), 1e-6, 4.0).beyond_damping_limit());
    CHECK(theory::assess_time_step(paper_bed<bed_sim<integrate::odeint_rk4>>(), 1e-6, 4.0).damping_limit_dt ==
          doctest::Approx(report.damping_limit_dt * 2.785 / 0.164));
    CHECK(
        theory::assess_time_step(paper_bed<bed_sim<integrate::odeint_velocity_verlet>>(), 1e-6, 4.0).damping_limit_dt ==
        doctest::Approx(report.damping_limit_dt * 2.0 / 0.164));
}

TEST_CASE("time step: bad arguments name the parameter") {
    const auto sim = paper_bed<bed_sim<integrate::gear<>>>();
    CHECK_THROWS_WITH_AS(theory::assess_time_step(sim, -1.0, 4.0), doctest::Contains("dt"), invalid_parameter);
    CHECK_THROWS_WITH_AS(theory::assess_time_step(sim, 1e-6, 0.0), doctest::Contains("max impact speed"),
                         invalid_parameter);
    bed_sim<integrate::gear<>> empty({material{}}, pair_table<hertz_coulomb::pair_parameters>(1));
    CHECK_THROWS_WITH_AS(theory::assess_time_step(empty, 1e-6, 1.0), doctest::Contains("particles"), invalid_parameter);
}

TEST_CASE("time step: a lone particle of a material is not paired with itself (a rigid intruder in a soft bed)") {
    // The paper's E test: a 70 GPa intruder among 5 MPa discs. Its shortest contact is with the
    // smallest disc (Hertz's E* of the two, at most twice the discs' own), not with itself.
    using sim_type = bed_sim<integrate::gear<>>;
    const std::vector<material> mats{
        {"glass", 5e6, 0.45, 2500}, {"rigid intruder", 7e10, 0.45, 2652.58}, {"wall", 5e6, 0.45, 2500}};
    pair_table<sim_type::pair_parameters> table(3, {{1.5e-6}, {10.0, 0.3}});
    sim_type sim(mats, table, boundary::box_walls(0.0, 0.5, 0.0, 2));
    const body_model sphere;
    for (int k = 0; k < 5; ++k)
        sim.particles().add(Eigen::Vector2d(0.02 * (k + 1), 0.01), 0.004 + 0.001 * k, 2500, 0, sphere);
    sim.particles().add(Eigen::Vector2d(0.3, 0.05), 0.03, 2652.58, 1, sphere);
    const auto& p = sim.particles();
    const auto with_disc = theory::viscoelastic_collision(
        1.5e-6, theory::pair_contact(mats[0], 0.004, p.mass[0], mats[1], 0.03, p.mass[5]), 1.0);
    const auto discs = theory::viscoelastic_collision(
        1.5e-6, theory::pair_contact(mats[0], 0.004, p.mass[0], mats[0], 0.004, p.mass[0]), 1.0);
    CHECK(with_disc.contact_time < discs.contact_time);  // the intruder's contact is the shortest
    CHECK(theory::assess_time_step(sim, 1e-6, 1.0).contact_time ==
          doctest::Approx(with_disc.contact_time).epsilon(1e-12));
    // A second intruder can meet the first: then their own contact (70 GPa on 70 GPa) counts.
    sim.particles().add(Eigen::Vector2d(0.4, 0.05), 0.03, 2652.58, 1, sphere);
    const auto intruders = theory::viscoelastic_collision(
        1.5e-6, theory::pair_contact(mats[1], 0.03, p.mass[5], mats[1], 0.03, p.mass[5]), 1.0);
    CHECK(intruders.contact_time < 0.3 * with_disc.contact_time);
    CHECK(theory::assess_time_step(sim, 1e-6, 1.0).contact_time ==
          doctest::Approx(intruders.contact_time).epsilon(1e-12));
}
