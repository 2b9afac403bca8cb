// Head-on collisions run in simulation<> (Gear, open boundary, box walls or periodic_x) against
// theory: the elastic Hertz contact time and overlap, the viscoelastic restitution series, a wall
// bounce, the linear spring-dashpot's design restitution, the time-step advisor, the paper's form
// of the Hertz stiffness, and a collision through the periodic seam.
// The Gear errors quoted below were measured with this file's collide() (docs/model.md).

#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

using namespace talus;
using vec = Eigen::Vector2d;

namespace {

const material glass{"glass", 5e6, 0.45, 2500.0};  // the paper's bed material
constexpr double paper_damping = 1.5e-6;           // a [s]

struct ball {
    double radius;
    double density;
    double young_modulus = glass.young_modulus;
};

double sphere_mass(const ball& b) {
    return body_model{}.mass(b.radius, b.density);
}

theory::head_on_contact pair_of(const ball& a, const ball& b) {
    material first = glass, second = glass;
    first.young_modulus = a.young_modulus;
    second.density = b.density;
    second.young_modulus = b.young_modulus;
    return theory::pair_contact(first, a.radius, sphere_mass(a), second, b.radius, sphere_mass(b));
}
theory::head_on_contact wall_of(const ball& a) {
    return theory::wall_contact(glass, a.radius, sphere_mass(a), glass);
}

/// Length of the periodic cell in collisions across the seam [m].
constexpr double seam_period = 0.2;

/// One head-on collision in simulation<> with the Gear integrator: `second` null means onto the
/// floor of a box. Contact starts when the overlap turns positive and ends when the law's
/// unclamped force `unclamped(overlap, rate)` turns negative (linear interpolation between
/// steps); the peak overlap is the vertex of a parabola through three samples. `across_seam`
/// (pairs only): periodic_x over [0, seam_period), the first ball just left of x = seam_period,
/// the second just right of x = 0, so they meet through the periodic seam.
template <class Normal, class Unclamped>
theory::collision_outcome collide(const typename Normal::parameters& law, const ball& first, const ball* second,
                                  double speed, double dt, Unclamped unclamped, bool across_seam = false) {
    using model = contact::model<Normal, contact::viscous_coulomb>;
    typename model::pair_parameters params;
    params.normal = law;
    material first_material = glass, second_material = glass;
    first_material.young_modulus = first.young_modulus;
    if (second) second_material.density = second->density, second_material.young_modulus = second->young_modulus;
    const pair_table<typename model::pair_parameters> table(2, params);
    const body_model sphere;
    const auto run = [&](auto sim) {
        sim.gravity().setZero();
        const double gap = 20.0 * speed * dt;
        if (!second) {
            sim.particles().add(vec(0.0, first.radius + gap), first.radius, first.density, 0, sphere, vec(0.0, -speed));
        } else {
            const double m1 = sphere_mass(first), m2 = sphere_mass(*second);
            const double x1 = across_seam ? seam_period - first.radius - 0.5 * gap : 0.0;
            double x2 = x1 + first.radius + second->radius + gap;
            if (across_seam) x2 -= seam_period;
            sim.particles().add(vec(x1, 0.0), first.radius, first.density, 0, sphere, vec(speed * m2 / (m1 + m2), 0.0));
            sim.particles().add(vec(x2, 0.0), second->radius, second->density, 1, sphere,
                                vec(-speed * m1 / (m1 + m2), 0.0));
        }
        sim.initialize(dt);
        const auto& p = sim.particles();
        const auto state = [&]() -> std::pair<double, double> {  // overlap, rate (> 0 approaching)
            if (!second) return {first.radius - p.position[0].y(), -p.velocity[0].y()};
            vec d = p.position[1] - p.position[0];
            sim.periodicity().minimum_image(d);
            return {first.radius + second->radius - d.norm(), (p.velocity[0] - p.velocity[1]).dot(d.normalized())};
        };
        auto [overlap, rate] = state();
        double start = -1.0, end = -1.0, max_overlap = 0.0, y[3] = {-1.0, -1.0, -1.0};
        for (long n = 0; n < 1000000; ++n) {
            const double t0 = sim.time(), d0 = overlap, g0 = unclamped(overlap, rate);
            sim.step();
            std::tie(overlap, rate) = state();
            if (start < 0.0 && overlap > 0.0) start = t0 + dt * (-d0) / (overlap - d0);
            if (start < 0.0) continue;
            y[0] = y[1], y[1] = y[2], y[2] = overlap;
            if (y[0] >= 0.0 && y[1] >= y[0] && y[1] >= y[2]) {
                const double curvature = y[0] - 2.0 * y[1] + y[2];
                const double shift = curvature < 0.0 ? 0.5 * (y[0] - y[2]) / curvature : 0.0;
                max_overlap = std::max(max_overlap, y[1] - 0.25 * (y[0] - y[2]) * shift);
            }
            const double g1 = unclamped(overlap, rate);
            if (end < 0.0 && g0 > 0.0 && g1 <= 0.0) end = t0 + dt * g0 / (g0 - g1);
            if (end >= 0.0 && overlap < 0.0) break;
        }
        if (end < 0.0 || overlap >= 0.0) throw std::runtime_error("the collision did not end");
        return theory::collision_outcome{-rate / speed, end - start, max_overlap};
    };
    if (second && across_seam)
        return run(simulation<space2, model, integrate::gear<>, boundary::periodic_x, drive::none>(
            {glass, second_material}, table, boundary::periodic_x(0.0, seam_period, -1.0, 0)));
    if (second)
        return run(simulation<space2, model, integrate::gear<>, boundary::open, drive::none>(
            {first_material, second_material}, table));
    return run(simulation<space2, model, integrate::gear<>, boundary::box_walls, drive::none>(
        {first_material, second_material}, table, boundary::box_walls(-1.0, 1.0, 0.0, 0)));
}

theory::collision_outcome hertz_collision(double damping, const ball& first, const ball* second, double speed,
                                          double dt, bool across_seam = false) {
    return collide<contact::hertz_viscoelastic>(
        {damping}, first, second, speed, dt, [damping](double d, double rate) { return d + damping * rate; },
        across_seam);
}

/// Relative tolerance (doctest's Approx adds an absolute 1 * epsilon unless scale is 0).
doctest::Approx approx(double value, double relative) {
    return doctest::Approx(value).epsilon(relative).scale(0.0);
}

const ball bed{0.005, 2500.0};          // the paper's mean disc
const ball light_large{0.006, 1000.0};  // for unequal pairs
// The paper's E test's intruder: 0.3 kg, D = 6 d, E = 70 GPa, on a 5 MPa disc.
const ball rigid_intruder{0.03, 2652.58, 7e10};

}  // namespace

TEST_CASE("theory: the Hertz constants are the closed forms") {
    // t_c v / d_max = 2 int_0^1 (1 - u^{5/2})^{-1/2} du, by the midpoint rule after u = 1 - s^2
    // (which removes the endpoint singularity): 2 int_0^1 2 s / sqrt(1 - (1 - s^2)^{5/2}) ds.
    double integral = 0.0;
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
        const double s = (i + 0.5) / n;
        integral += 2.0 * s / std::sqrt(1.0 - std::pow(1.0 - s * s, 2.5)) / n;
    }
    CHECK(theory::hertz_duration_per_overlap() == approx(2.0 * integral, 1e-8));
    CHECK(theory::hertz_duration_coefficient() == approx(2.868265699, 1e-9));
    // C1 = sqrt(pi) Gamma(3/5) / (2^{1/5} 5^{2/5} Gamma(21/10)) (Schwager and Poeschel 1998).
    const double c1 =
        std::sqrt(std::numbers::pi) * std::tgamma(0.6) / (std::pow(2.0, 0.2) * std::pow(5.0, 0.4) * std::tgamma(2.1));
    CHECK(-theory::restitution_series_coefficients[2] == approx(c1, 1e-15));
    CHECK(c1 == approx(1.15345, 1e-5));
}

TEST_CASE("theory: the reference integration reproduces the elastic limit and the series") {
    const auto elastic = theory::dimensionless_collision(0.0);
    CHECK(elastic.restitution == approx(1.0, 1e-10));
    CHECK(elastic.max_overlap == approx(std::pow(1.25, 0.4), 1e-12));  // (5/4)^{2/5}
    CHECK(elastic.contact_time == approx(std::pow(1.25, 0.4) * theory::hertz_duration_per_overlap(), 1e-12));
    // (1 - e) / beta -> C1 as beta -> 0; the next terms are -h4 beta - h5 beta^{3/2}. The
    // integration's error (~3e-12 in e) divided by beta = 1e-4 stays below 1e-7.
    const double beta = 1e-4;
    CHECK((1.0 - theory::dimensionless_collision(beta).restitution) / beta ==
          approx(1.1534488580952888 - 0.798267 * beta - 0.266667 * beta * std::sqrt(beta), 1e-7));
    // Where the series converges fast, it and the integration agree to its first omitted term,
    // about +0.4 beta^4 (measured 3.9e-9 at beta = 0.01), plus the integration's ~3e-12.
    for (double b : {1e-4, 1e-3, 1e-2, 2e-2}) {
        CAPTURE(b);
        const double e = theory::dimensionless_collision(b).restitution;
        CHECK(std::abs(theory::restitution_series(b) - e) < 0.6 * b * b * b * b + 1e-11);
        // Truncating after h5 leaves the h6 term, -0.52 beta^3, in view: the coefficients matter.
        CHECK(std::abs(theory::restitution_series(b, 5) - e) > 0.4 * b * b * b);
    }
}

TEST_CASE("elastic Hertz collision: contact time and maximum overlap match the analytic formulas") {
    // Gear's errors at dt = t_c / 1000 (measured): e - 1 = 2.4e-8, t_c 3.0e-9, d_max 1.2e-8 relative,
    // shrinking as dt^2.5 (the sqrt(d) force onset); the tolerances leave a factor ~4-30.
    struct case_t {
        const char* name;
        ball first;
        const ball* second;
    };
    const case_t cases[] = {{"equal discs", bed, &bed},
                            {"unequal discs", bed, &light_large},
                            {"two materials: 5 MPa disc, 70 GPa intruder", bed, &rigid_intruder},
                            {"wall", bed, nullptr}};
    for (const auto& c : cases) {
        for (double v : {0.1, 1.0, 4.0}) {
            CAPTURE(c.name);
            CAPTURE(v);
            const auto contact = c.second ? pair_of(c.first, *c.second) : wall_of(c.first);
            const double tc = theory::elastic_contact_time(contact, v);
            const auto r = hertz_collision(0.0, c.first, c.second, v, tc / 1000.0);
            CHECK(r.restitution == approx(1.0, 1e-7));
            CHECK(r.contact_time == approx(tc, 1e-8));
            CHECK(r.max_overlap == approx(theory::elastic_max_overlap(contact, v), 5e-8));
        }
    }
    // The error falls at least like dt^2: halving dt cuts it by more than 4.
    const double tc = theory::elastic_contact_time(pair_of(bed, bed), 1.0);
    const double coarse = hertz_collision(0.0, bed, &bed, 1.0, tc / 100.0).restitution - 1.0;
    const double fine = hertz_collision(0.0, bed, &bed, 1.0, tc / 200.0).restitution - 1.0;
    CHECK(std::abs(fine) * 4.0 < std::abs(coarse));
}

TEST_CASE("two materials: Hertz's E* of the pair, so a rigid body on a 5 MPa disc is at most twice as stiff") {
    // 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, written out; E2 -> inf leaves E1 / (1 - nu1^2).
    const double nu2 = 1.0 - glass.poisson_ratio * glass.poisson_ratio;
    const double mixed = 1.0 / (nu2 / 5e6 + nu2 / 7e10);
    const auto contact = pair_of(bed, rigid_intruder);
    CHECK(contact.effective_modulus == approx(mixed, 1e-14));
    const ball like_intruder{rigid_intruder.radius, rigid_intruder.density};  // the intruder at 5 MPa
    const double same = pair_of(bed, like_intruder).effective_modulus;
    CHECK(contact.effective_modulus / same == approx(2.0 / (1.0 + 5e6 / 7e10), 1e-14));
    // The collision in simulation<>: its time is the mixed pair's, (E*/E*_same)^(-2/5) of the
    // like pair's (1.32 times shorter).
    const double tc = theory::elastic_contact_time(contact, 1.0);
    const double tc_same = theory::elastic_contact_time(pair_of(bed, like_intruder), 1.0);
    CHECK(tc / tc_same == approx(std::pow(contact.effective_modulus / same, -0.4), 1e-12));
    const auto r = hertz_collision(0.0, bed, &rigid_intruder, 1.0, tc / 1000.0);
    CHECK(r.contact_time == approx(tc, 1e-8));
    const auto r_same = hertz_collision(0.0, bed, &like_intruder, 1.0, tc_same / 1000.0);
    CHECK(r_same.contact_time == approx(tc_same, 1e-8));
    CHECK(r.contact_time < 0.77 * r_same.contact_time);
}

TEST_CASE("viscoelastic collision: e(v) follows the Schwager-Poeschel / Ramirez et al. series, 0.1-4 m/s") {
    const auto contact = pair_of(bed, bed);
    SUBCASE("the paper's a = 1.5e-6 s") {
        // beta <= 0.006: the series' truncation (~0.4 beta^4 < 1e-9) is negligible; the tolerance
        // is Gear's error at t_c / 2000 (measured 6e-8 at 1 m/s) with a margin.
        for (double v : {0.1, 0.5, 1.0, 2.0, 4.0}) {
            CAPTURE(v);
            const double tc = theory::elastic_contact_time(contact, v);
            const auto r = hertz_collision(paper_damping, bed, &bed, v, tc / 2000.0);
            CHECK(r.restitution == approx(theory::restitution_series(paper_damping, contact, v), 5e-7));
            const auto ref = theory::viscoelastic_collision(paper_damping, contact, v);
            CHECK(r.contact_time == approx(ref.contact_time, 1e-7));
            CHECK(r.max_overlap == approx(ref.max_overlap, 2e-7));
        }
        // The paper's claim: e varies by less than 0.3 % over 0.1-4 m/s. For a pair it is 0.30 %.
        const double spread = theory::restitution_series(paper_damping, contact, 0.1) -
                              theory::restitution_series(paper_damping, contact, 4.0);
        CHECK(spread == approx(0.00299, 0.01));
    }
    SUBCASE("a stronger damping (e = 0.95 at 1 m/s), where the series' truncation limits") {
        const double a = theory::damping_for_restitution(0.95, contact, 1.0);
        // beta = 0.036 .. 0.06 over 0.1 .. 4 m/s: truncation after h7 ~ 0.4 beta^4 <= 6e-6 (measured
        // 5.8e-6 at beta = 0.06); Gear at t_c / 2000 adds <= 2e-6. Tolerance 1.5e-5.
        for (double v : {0.1, 0.5, 1.0, 2.0, 4.0}) {
            CAPTURE(v);
            const double tc = theory::elastic_contact_time(contact, v);
            const auto r = hertz_collision(a, bed, &bed, v, tc / 2000.0);
            CHECK(std::abs(r.restitution - theory::restitution_series(a, contact, v)) < 1.5e-5);
            // Against the reference integration only Gear's error remains.
            CHECK(std::abs(r.restitution - theory::viscoelastic_collision(a, contact, v).restitution) < 3e-6);
        }
    }
}

TEST_CASE("wall bounce: a sphere on the floor is a pair collision with infinite radius and mass") {
    const auto wall = wall_of(bed);
    for (double v : {0.1, 1.0, 4.0}) {
        CAPTURE(v);
        const double tc = theory::elastic_contact_time(wall, v);
        const auto r = hertz_collision(paper_damping, bed, nullptr, v, tc / 2000.0);
        CHECK(r.restitution == approx(theory::restitution_series(paper_damping, wall, v), 5e-7));
        CHECK(r.contact_time == approx(theory::viscoelastic_collision(paper_damping, wall, v).contact_time, 1e-7));
        CHECK(r.restitution >
              theory::restitution_series(paper_damping, pair_of(bed, bed), v));  // softer contact per mass
    }
    // Equal spheres of one material: beta_wall(v) = beta_pair(v / 2) exactly, so the simulated
    // wall bounce at 1 m/s must equal the simulated pair collision at 0.5 m/s.
    const double dt = theory::elastic_contact_time(wall, 1.0) / 2000.0;
    const double on_wall = hertz_collision(8e-5, bed, nullptr, 1.0, dt).restitution;
    const double in_pair = hertz_collision(8e-5, bed, &bed, 0.5, dt).restitution;
    CHECK(on_wall == approx(in_pair, 5e-6));
    CHECK(on_wall == approx(0.8220855, 5e-6));  // the reference integration
}

TEST_CASE("linear spring-dashpot: the restitution equals its design e") {
    // The force jumps to gamma v at first touch, so Gear's error here is first order in dt:
    // |de| ~ (1 - e) / (steps per contact) (measured 4.3e-5 for e = 0.5 at t_c / 8000).
    const double m_eff = 0.5 * sphere_mass(bed);
    for (double e : {0.5, 0.8, 0.95}) {
        CAPTURE(e);
        const contact::linear_spring_dashpot::parameters law{1e4, e};
        const material unused{};
        const auto cache = contact::linear_spring_dashpot::make_cache({unused, unused, 0.0025, m_eff}, law);
        const auto exact = theory::linear_dashpot_collision(m_eff, law, 1.0);
        CHECK(exact.restitution == approx(e, 1e-12));
        const auto r = collide<contact::linear_spring_dashpot>(
            law, bed, &bed, 1.0, exact.contact_time / 8000.0,
            [&](double d, double rate) { return cache.stiffness * d + cache.damping * rate; });
        CHECK(std::abs(r.restitution - e) < 1e-4);
        CHECK(r.contact_time == approx(exact.contact_time, 1e-6));
        CHECK(r.max_overlap == approx(exact.max_overlap, 2e-4));
    }
    // The unclamped formula gamma = 2 sqrt(m k) (-ln e) / sqrt(pi^2 + ln^2 e) would give 0.8081 here.
    CHECK(contact::clamped_dashpot_restitution(
              -std::log(0.8) / std::sqrt(std::numbers::pi * std::numbers::pi + std::log(0.8) * std::log(0.8))) ==
          approx(0.80810, 1e-4));
    CHECK_THROWS_AS(contact::clamped_dashpot_damping_ratio(0.1), invalid_parameter);
}

TEST_CASE(
    "Hertz with a constant dashpot (LAMMPS's damping velocity): the simulation against the reference integration") {
    const auto c = pair_of(bed, bed);
    // The reference: eta = 0 is the elastic Hertz collision (closed forms); halving its step changes
    // nothing that matters.
    const auto elastic = theory::hertz_dashpot_collision(c, 0.0, 1.0);
    CHECK(elastic.restitution == approx(1.0, 1e-8));
    CHECK(elastic.contact_time == approx(theory::elastic_contact_time(c, 1.0), 1e-7));
    CHECK(elastic.max_overlap == approx(theory::elastic_max_overlap(c, 1.0), 1e-7));
    for (double eta : {6.528e-3, 0.05}) {
        for (double v : {0.3, 1.0, 3.0}) {
            CAPTURE(eta);
            CAPTURE(v);
            const auto exact = theory::hertz_dashpot_collision(c, eta, v);
            const auto finer = theory::hertz_dashpot_collision(c, eta, v, 40000);
            CHECK(exact.restitution == approx(finer.restitution, 1e-7));
            CHECK(exact.contact_time == approx(finer.contact_time, 1e-7));
            CHECK(exact.restitution < 1.0);
            const contact::hertz_dashpot::parameters law{eta};
            const double k = c.stiffness();
            const auto r = collide<contact::hertz_dashpot>(
                law, bed, &bed, v, exact.contact_time / 2000.0,
                [&](double d, double rate) { return k * d * std::sqrt(std::max(d, 0.0)) + eta * rate; });
            CHECK(r.restitution == approx(exact.restitution, 2e-4));
            CHECK(r.contact_time == approx(exact.contact_time, 2e-4));
        }
    }
    // A stronger dashpot dissipates more; the paper's law at its a is far from this one at slow impacts.
    CHECK(theory::hertz_dashpot_collision(c, 0.05, 1.0).restitution <
          theory::hertz_dashpot_collision(c, 6.528e-3, 1.0).restitution);
}

TEST_CASE("time-step advisor: contact time at the fastest impact and a dt that resolves it") {
    const auto contact = pair_of(bed, bed);
    const auto advice = theory::advise_time_step(contact, {paper_damping}, 4.0);
    const auto at_four = theory::viscoelastic_collision(paper_damping, contact, 4.0);
    CHECK(advice.contact_time == approx(at_four.contact_time, 1e-12));
    CHECK(advice.contact_time == approx(9.662e-4, 1e-3));
    CHECK(advice.recommended_dt == approx(advice.contact_time / 50.0, 1e-14));
    CHECK_FALSE(advice.too_large(1e-6));  // the paper's dt: ~970 steps per contact
    CHECK(advice.steps_in_contact(1e-6) == approx(966.2, 1e-3));
    CHECK_FALSE(advice.too_large(advice.recommended_dt));
    CHECK(advice.too_large(1.01 * advice.recommended_dt));
    CHECK(advice.too_large(1e-4));

    // At the recommended dt the fastest collision is resolved: measured |de| = 2.7e-5, t_c 8e-6
    // relative. At 2.5 times that dt (20 steps per contact, flagged) the error in e is over 1e-4.
    const auto good = hertz_collision(paper_damping, bed, &bed, 4.0, advice.recommended_dt);
    CHECK(std::abs(good.restitution - at_four.restitution) < 6e-5);
    CHECK(good.contact_time == approx(at_four.contact_time, 3e-5));
    const double flagged_dt = 2.5 * advice.recommended_dt;
    CHECK(advice.too_large(flagged_dt));
    const auto coarse = hertz_collision(paper_damping, bed, &bed, 4.0, flagged_dt);
    CHECK(std::abs(coarse.restitution - at_four.restitution) > 1e-4);

    // The linear law: one contact time for all speeds, from the exact clamped solution.
    const contact::linear_spring_dashpot::parameters linear{1e4, 0.8};
    const auto linear_advice = theory::advise_time_step(0.5 * sphere_mass(bed), linear);
    CHECK(linear_advice.contact_time == approx(7.677643e-4, 1e-6));
    CHECK(linear_advice.recommended_dt == approx(linear_advice.contact_time / 50.0, 1e-14));

    // The Rayleigh time of the paper's disc: pi R sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)).
    const double shear = 5e6 / 2.9;
    CHECK(theory::rayleigh_time(0.005, glass) ==
          approx(std::numbers::pi * 0.005 * std::sqrt(2500.0 / shear) / (0.1631 * 0.45 + 0.8766), 1e-14));
    CHECK(theory::rayleigh_time(0.005, glass) == approx(6.296e-4, 1e-3));
    CHECK_THROWS_AS(theory::advise_time_step(contact, {paper_damping}, 0.0), invalid_parameter);
}

TEST_CASE("damping_for_restitution inverts the collision") {
    const auto pair = pair_of(bed, bed);
    const auto wall = wall_of(bed);
    const double a_pair = theory::damping_for_restitution(0.8, pair, 1.0);
    const double a_wall = theory::damping_for_restitution(0.8, wall, 1.0);
    CHECK(theory::viscoelastic_collision(a_pair, pair, 1.0).restitution == approx(0.8, 1e-10));
    CHECK(theory::viscoelastic_collision(a_wall, wall, 1.0).restitution == approx(0.8, 1e-10));
    // The paper's parameters: a for e = 0.8 at 1 m/s is ~53 (pair) and ~61 (wall) times its 1.5e-6 s.
    CHECK(a_pair == approx(7.9764e-5, 1e-4));
    CHECK(a_wall == approx(9.1625e-5, 1e-4));
    // The simulation agrees with the reference integration at that damping.
    const double dt = theory::elastic_contact_time(pair, 1.0) / 2000.0;
    CHECK(hertz_collision(a_pair, bed, &bed, 1.0, dt).restitution == approx(0.8, 5e-6));
    CHECK_THROWS_WITH_AS(theory::damping_for_restitution(1.0, pair, 1.0), "restitution: must lie in [0.05, 1), got 1",
                         invalid_parameter);
    CHECK_THROWS_WITH_AS(theory::damping_for_restitution(0.04, pair, 1.0),
                         "restitution: must lie in [0.05, 1), got 0.04", invalid_parameter);
    CHECK_THROWS_AS(theory::damping_for_restitution(0.8, pair, -1.0), invalid_parameter);
}

TEST_CASE("Hertz stiffness: the simulation's k is the paper's E sqrt(2 d_eff) / (3 (1 - nu^2))") {
    // docs/model.md: d_eff = d_i d_j / (d_i + d_j) = 2 R_eff; a wall has infinite radius, so
    // d_eff is the disc's own diameter. Same E and nu for all bodies (the paper's form needs it).
    const double E = glass.young_modulus, nu = glass.poisson_ratio;
    const auto paper_k = [&](double d_eff) { return E * std::sqrt(2.0 * d_eff) / (3.0 * (1.0 - nu * nu)); };
    material intruder = glass;
    intruder.density = 1000.0;
    using model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
    const pair_table<model::pair_parameters> table(2, model::pair_parameters{{paper_damping}, {10.0, 0.3}});
    const body_model sphere;
    SUBCASE("pairs, read from the contact list's cache") {
        struct pair_case {
            const char* name;
            double d1, d2;
        };
        for (const auto& c : {pair_case{"bed-bed", 0.01, 0.01}, pair_case{"bed-intruder 1:6", 0.01, 0.06}}) {
            CAPTURE(c.name);
            simulation<space2, model, integrate::gear<>, boundary::open, drive::none> sim({glass, intruder}, table);
            sim.gravity().setZero();
            sim.particles().add(vec(0.0, 0.0), 0.5 * c.d1, glass.density, 0, sphere);
            sim.particles().add(vec(0.5 * (c.d1 + c.d2) - 1e-5, 0.0), 0.5 * c.d2, intruder.density, 1, sphere);
            sim.initialize(1e-6);
            REQUIRE(sim.contacts().size() == 1);
            const double d_eff = c.d1 * c.d2 / (c.d1 + c.d2);
            CHECK(sim.contacts()[0].cache.normal.stiffness == approx(paper_k(d_eff), 1e-14));
        }
    }
    SUBCASE("a disc on the floor, read from the wall force at rest: F = k d^{3/2}") {
        const double d = 0.01, overlap = 2e-5;
        simulation<space2, model, integrate::gear<>, boundary::box_walls, drive::none> sim(
            {glass, intruder}, table, boundary::box_walls(-1.0, 1.0, 0.0, 0));
        sim.gravity().setZero();
        sim.particles().add(vec(0.0, 0.5 * d - overlap), 0.5 * d, glass.density, 0, sphere);
        sim.initialize(1e-6);
        sim.evaluate_forces(0.0);
        const vec f = sim.particles().force[0];
        CHECK(std::abs(f.x()) < 1e-15 * f.y());  // at rest: no tangential force
        CHECK(f.y() / std::pow(overlap, 1.5) == approx(paper_k(d), 1e-12));
        // Not the pair value for two such discs (d_eff = d / 2): the wall counts as infinite radius.
        CHECK(paper_k(d) == approx(std::sqrt(2.0) * paper_k(0.5 * d), 1e-15));
    }
}

TEST_CASE("periodic seam: a head-on collision through the seam of periodic_x is the open collision") {
    // The pair meets through the periodic_x seam (minimum image in the contact geometry and the
    // neighbour list; a missed pair would pass through and throw). Only rounding differs:
    // positions near 0.2 m instead of 0 (ulp 2.8e-17 m against peak overlaps of 4e-5 .. 4e-4 m).
    // Measured relative differences <= 5e-12 in e, t_c and d_max; tolerance 1e-10.
    for (double v : {0.1, 1.0}) {
        for (const ball* second : {&bed, &light_large}) {
            CAPTURE(v);
            CAPTURE(second->radius);
            const double dt = theory::elastic_contact_time(pair_of(bed, *second), v) / 2000.0;
            const auto open = hertz_collision(paper_damping, bed, second, v, dt);
            const auto seam = hertz_collision(paper_damping, bed, second, v, dt, true);
            MESSAGE("v " << v << ": e open " << open.restitution << ", seam - open: e "
                         << seam.restitution - open.restitution << ", t_c " << seam.contact_time - open.contact_time
                         << ", d_max " << seam.max_overlap - open.max_overlap);
            CHECK(open.restitution < 0.999);  // a dissipative collision, so e is not trivially 1
            CHECK(seam.restitution == approx(open.restitution, 1e-10));
            CHECK(seam.contact_time == approx(open.contact_time, 1e-10));
            CHECK(seam.max_overlap == approx(open.max_overlap, 1e-10));
        }
    }
}
