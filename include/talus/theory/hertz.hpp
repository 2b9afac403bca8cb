#pragma once
/// \file
/// Closed-form and reference results for one head-on contact: Hertz duration and overlap,
/// the restitution coefficient of the viscoelastic (Brilliantov) law, the Rayleigh time and a
/// time-step advisor. Derivations, sources and measured numbers: docs/model.md.
///
/// Every function here describes the law exactly as `contact::hertz_viscoelastic` implements it:
///   m_eff d'' = -max(0, k (d^{3/2} + a d^{1/2} d')),  k = (4/3) E* sqrt(R_eff),
/// with d the overlap, d' > 0 while approaching and a the damping time [s]. The force is never
/// attractive, so a collision ends when the force reaches zero (before the overlap does).

#include <talus/contact/hertz_dashpot.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/linear_spring_dashpot.hpp>
#include <talus/core/error.hpp>
#include <talus/core/material.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <numbers>
#include <string>

namespace talus::theory {

/// The reduced two-body quantities of a contact, as the simulation forms them.
struct head_on_contact {
    double effective_radius;   ///< R_eff = r1 r2 / (r1 + r2); r for a wall [m]
    double effective_mass;     ///< m_eff = m1 m2 / (m1 + m2); m for a wall [kg]
    double effective_modulus;  ///< E*: 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 [Pa]

    /// The Hertz constant k [N/m^{3/2}], identical to `hertz_viscoelastic`'s.
    double stiffness() const { return 4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius); }
};

/// Two particles (radius [m], mass [kg]) of materials `a` and `b`.
inline head_on_contact pair_contact(const material& a, double radius_a, double mass_a, const material& b,
                                    double radius_b, double mass_b) {
    require_positive("radius", radius_a);
    require_positive("radius", radius_b);
    require_positive("mass", mass_a);
    require_positive("mass", mass_b);
    return {radius_a * radius_b / (radius_a + radius_b), mass_a * mass_b / (mass_a + mass_b), effective_modulus(a, b)};
}

/// A particle against a flat wall of material `wall`: the wall has infinite radius and mass.
inline head_on_contact wall_contact(const material& particle, double radius, double mass, const material& wall) {
    require_positive("radius", radius);
    require_positive("mass", mass);
    return {radius, mass, effective_modulus(particle, wall)};
}

// --- elastic Hertz collision ------------------------------------------------------------------

/// t_c v / d_max for an elastic Hertz collision: 2 int_0^1 (1 - u^{5/2})^{-1/2} du
/// = (4/5) B(2/5, 1/2) = (4/5) sqrt(pi) Gamma(2/5) / Gamma(9/10) = 2.94328...
inline double hertz_duration_per_overlap() {
    return 0.8 * std::sqrt(std::numbers::pi) * std::tgamma(0.4) / std::tgamma(0.9);
}

/// The constant of t_c = C (m_eff^2 / (R_eff E*^2 v))^{1/5}: C = (15/16)^{2/5} (4/5) B(2/5, 1/2) = 2.86827...
inline double hertz_duration_coefficient() {
    return std::pow(15.0 / 16.0, 0.4) * hertz_duration_per_overlap();
}

/// Maximum overlap of an elastic head-on collision at impact speed v [m/s]:
/// d_max = (15 m_eff v^2 / (16 E* sqrt(R_eff)))^{2/5} = (5 m_eff v^2 / (4 k))^{2/5}.
inline double elastic_max_overlap(const head_on_contact& c, double impact_speed) {
    require_positive("impact speed", impact_speed);
    return std::pow(15.0 * c.effective_mass * impact_speed * impact_speed /
                        (16.0 * c.effective_modulus * std::sqrt(c.effective_radius)),
                    0.4);
}

/// Duration of an elastic head-on collision [s]: t_c = 2.86827 (m_eff^2 / (R_eff E*^2 v))^{1/5}.
inline double elastic_contact_time(const head_on_contact& c, double impact_speed) {
    require_positive("impact speed", impact_speed);
    return hertz_duration_coefficient() *
           std::pow(c.effective_mass * c.effective_mass /
                        (c.effective_radius * c.effective_modulus * c.effective_modulus * impact_speed),
                    0.2);
}

// --- viscoelastic collision -------------------------------------------------------------------

/// The one dimensionless group of a head-on viscoelastic collision:
/// beta = a (k / m_eff)^{2/5} v^{1/5}. In Brilliantov's notation (F = rho (xi^{3/2} + (3/2) A
/// xi^{1/2} xi')) a = (3/2) A and beta = (3/2) A (rho/m_eff)^{2/5} v^{1/5}.
inline double damping_parameter(double damping_time, const head_on_contact& c, double impact_speed) {
    require_positive("impact speed", impact_speed);
    if (!(damping_time >= 0.0) || !std::isfinite(damping_time))
        throw invalid_parameter("damping time", "must be finite and >= 0");
    return damping_time * std::pow(c.stiffness() / c.effective_mass, 0.4) * std::pow(impact_speed, 0.2);
}

/// Coefficients h_k of e = sum_k h_k (beta^{1/2})^k = sum_k h_k (a^{1/2} (k/m)^{1/5})^k v^{k/10}.
/// The form (powers of v^{1/10}) is that of Ramirez, Poeschel, Brilliantov and Schwager,
/// PRE 60, 4465 (1999); h_2 = -C1 and h_4 = C2 of Schwager and Poeschel, PRE 57, 650 (1998),
/// C1 = sqrt(pi) Gamma(3/5) / (2^{1/5} 5^{2/5} Gamma(21/10)) = 1.153449 (closed form, verified in
/// tests), C2 = 0.798267. h_5 != 0 comes from the force never being attractive (Schwager and
/// Poeschel, PRE 78, 051304 (2008)); it vanishes when the attractive tail is kept.
/// h_4 .. h_7 were computed here: quad-precision integrations of the dimensionless collision at
/// 36 values of beta in [1e-5, 2e-2], least-squares fit (docs/model.md, "Restitution"); h_2 .. h_5
/// agree with the expansion of Mueller and Poeschel's [1/4] Pade approximant, PRE 84, 021302 (2011).
/// Digits: h_4, h_5 to 6; h_6 to 4; h_7 to 2. The first omitted term is about +0.39 beta^4.
inline constexpr std::array<double, 8> restitution_series_coefficients{
    1.0, 0.0, -1.1534488580952888, 0.0, 0.798267, 0.266667, -0.52288, -0.462};

/// e(beta) from the series, summed up to (beta^{1/2})^highest_power (at most 7).
/// Useful for beta below ~0.05 (e above ~0.95); use `viscoelastic_collision` beyond.
inline double restitution_series(double beta, std::size_t highest_power = 7) {
    if (!(beta >= 0.0) || !std::isfinite(beta)) throw invalid_parameter("beta", "must be finite and >= 0");
    const std::size_t top = std::min(highest_power, restitution_series_coefficients.size() - 1);
    const double x = std::sqrt(beta);
    double sum = 0.0;
    for (std::size_t k = top + 1; k-- > 0;) sum = sum * x + restitution_series_coefficients[k];
    return sum;
}

/// The series for damping time a [s] at impact speed v [m/s].
inline double restitution_series(double damping_time, const head_on_contact& c, double impact_speed,
                                 std::size_t highest_power = 7) {
    return restitution_series(damping_parameter(damping_time, c, impact_speed), highest_power);
}

/// Outcome of one head-on collision.
struct collision_outcome {
    double restitution;   ///< e = -(separation speed) / (impact speed)
    double contact_time;  ///< time with a non-zero normal force [s]
    double max_overlap;   ///< [m]
};

namespace detail {
struct phase_state {
    double x, v;
};
/// Fixed-step RK4 of x'' = -max(0, x^{3/2} + beta x^{1/2} x'), x(0) = 0, x'(0) = 1 (overlap in
/// units of (m v^2 / k)^{2/5}, time in that length over v). The first part runs in tau = sqrt(t),
/// where the sqrt(x) ~ sqrt(t) start is smooth; events (turning point, force zero) are located
/// by solving for the length of the last partial step, so the result converges as h^4.
inline collision_outcome integrate_dimensionless(double beta, int steps) {
    const auto force = [beta](const phase_state& s, double sqrt_x) {
        return std::max(sqrt_x * (s.x + beta * s.v), 0.0);
    };
    // Phase 1 in tau: dx/dtau = 2 tau v, dv/dtau = -2 tau F; sqrt(x) = tau sqrt(x / tau^2).
    const auto d_tau = [&](double tau, const phase_state& s) {
        const double sx = tau > 0.0 ? tau * std::sqrt(std::max(s.x, 0.0) / (tau * tau)) : 0.0;
        return phase_state{2.0 * tau * s.v, -2.0 * tau * force(s, sx)};
    };
    const auto d_t = [&](double, const phase_state& s) {
        return phase_state{s.v, -force(s, std::sqrt(std::max(s.x, 0.0)))};
    };
    const auto rk4 = [](auto&& f, double t, const phase_state& s, double h) {
        const phase_state k1 = f(t, s);
        const phase_state k2 = f(t + 0.5 * h, {s.x + 0.5 * h * k1.x, s.v + 0.5 * h * k1.v});
        const phase_state k3 = f(t + 0.5 * h, {s.x + 0.5 * h * k2.x, s.v + 0.5 * h * k2.v});
        const phase_state k4 = f(t + h, {s.x + h * k3.x, s.v + h * k3.v});
        return phase_state{s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
                           s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
    };
    // Length of the partial step from s at which g(state) crosses zero (g(s) > 0 >= g(full step)).
    const auto partial = [&](auto&& f, double t, const phase_state& s, double h, auto&& g) {
        double lo = 0.0, hi = h, g_lo = g(s), g_hi = g(rk4(f, t, s, h));
        for (int it = 0; it < 100 && hi - lo > 1e-15 * h; ++it) {
            double mid = lo - g_lo * (hi - lo) / (g_hi - g_lo);
            if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
            const double g_mid = g(rk4(f, t, s, mid));
            if (g_mid == 0.0) return mid;
            if (g_mid > 0.0) lo = mid, g_lo = g_mid;
            else hi = mid, g_hi = g_mid;
            // Illinois step keeps regula falsi from stalling on one side.
            if (g_mid > 0.0) g_hi *= 0.5;
            else g_lo *= 0.5;
        }
        return 0.5 * (lo + hi);
    };
    const auto speed = [](const phase_state& s) { return s.v; };
    const auto force_sign = [beta](const phase_state& s) { return s.x + beta * s.v; };

    collision_outcome out{0.0, 0.0, 0.0};
    bool turned = false;
    const auto phase2 = [&](phase_state s, double t, double h) -> collision_outcome {
        for (long n = 0; n < 1000L * steps; ++n) {
            const phase_state next = rk4(d_t, t, s, h);
            if (!turned && next.v <= 0.0) {
                const double part = partial(d_t, t, s, h, speed);
                out.max_overlap = rk4(d_t, t, s, part).x;
                turned = true;
            }
            if (turned && force_sign(next) <= 0.0) {
                const double part = partial(d_t, t, s, h, force_sign);
                out.restitution = -rk4(d_t, t, s, part).v;
                out.contact_time = t + part;
                return out;
            }
            s = next;
            t += h;
        }
        throw simulation_failure("theory::viscoelastic_collision: the contact did not end");
    };

    // Phase 1 covers t in [0, 1/4] (a quarter of an elastic half-period) unless an event comes first.
    const double tau_end = 0.5;
    const double h_tau = tau_end / steps;
    phase_state s{0.0, 1.0};
    for (int n = 0; n < steps; ++n) {
        const double tau = n * h_tau;
        const phase_state next = rk4(d_tau, tau, s, h_tau);
        if (next.v <= 0.0 || force_sign(next) <= 0.0) {
            // Very strong damping: events inside phase 1. Restart phase 2 from here in t.
            return phase2(s, tau * tau, (tau_end * tau_end) / steps);
        }
        s = next;
    }
    return phase2(s, tau_end * tau_end, 3.0 / steps);
}
}  // namespace detail

/// The dimensionless collision (restitution, duration in units of d0 / v, max overlap in units
/// of d0, d0 = (m_eff v^2 / k)^{2/5}) by RK4 at `steps` and 2 `steps`, Richardson-extrapolated.
/// Accuracy about 1e-12 in e for beta <= 1 at the default.
inline collision_outcome dimensionless_collision(double beta, int steps = 2000) {
    if (!(beta >= 0.0) || !std::isfinite(beta)) throw invalid_parameter("beta", "must be finite and >= 0");
    if (steps < 16) throw invalid_parameter("steps", "must be at least 16");
    const collision_outcome coarse = detail::integrate_dimensionless(beta, steps);
    const collision_outcome fine = detail::integrate_dimensionless(beta, 2 * steps);
    const auto extrapolate = [](double c, double f) { return (16.0 * f - c) / 15.0; };
    return {extrapolate(coarse.restitution, fine.restitution), extrapolate(coarse.contact_time, fine.contact_time),
            extrapolate(coarse.max_overlap, fine.max_overlap)};
}

/// Reference solution of one head-on viscoelastic collision (independent of `simulation<>`):
/// accurate integration of the law above, then scaled to SI units.
inline collision_outcome viscoelastic_collision(double damping_time, const head_on_contact& c, double impact_speed) {
    const double beta = damping_parameter(damping_time, c, impact_speed);
    const collision_outcome u = dimensionless_collision(beta);
    const double length = std::pow(c.effective_mass * impact_speed * impact_speed / c.stiffness(), 0.4);
    return {u.restitution, u.contact_time * length / impact_speed, u.max_overlap * length};
}

/// The restitutions `damping_for_restitution` accepts, [0.05, 1) (e = 1 needs no damping); a
/// function of its own so that a program can check its flag against the same range.
inline void require_calibratable_restitution(const std::string& parameter, double restitution) {
    require_in_interval(parameter, restitution, 0.05, 1.0, interval_ends::closed_open);
}

/// The damping time a [s] that gives restitution `restitution` at `impact_speed` [m/s]: bisection
/// (then regula falsi) on beta over `dimensionless_collision`, the accurate integration of the
/// collision, not on the series (which is poor below e ~ 0.95). Valid for e in [0.05, 1).
inline double damping_for_restitution(double restitution, const head_on_contact& c, double impact_speed) {
    require_calibratable_restitution("restitution", restitution);
    require_positive("impact speed", impact_speed);
    const auto e_of = [](double beta) { return dimensionless_collision(beta, 1000).restitution; };
    double lo = 0.0, hi = 0.1;
    while (e_of(hi) > restitution) {
        lo = hi;
        hi *= 2.0;
        if (hi > 1e4) throw invalid_parameter("restitution", "not reachable by the viscoelastic law");
    }
    for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (e_of(mid) > restitution ? lo : hi) = mid;
    }
    const double beta = 0.5 * (lo + hi);
    return beta / (std::pow(c.stiffness() / c.effective_mass, 0.4) * std::pow(impact_speed, 0.2));
}

// --- linear spring-dashpot collision ----------------------------------------------------------

/// Exact head-on collision of the linear law m x'' = -max(0, k x + gamma x') (x = overlap),
/// gamma as `linear_spring_dashpot` sets it for this effective mass. With b = gamma / (2 m),
/// w0^2 = k / m, w^2 = w0^2 - b^2 (underdamped), x = (v / w) e^{-b t} sin(w t); the force reaches
/// zero (before x does) at w t_f = pi - atan2(2 b w, w^2 - b^2), and e = -x'(t_f) / v
/// (Schwager and Poeschel, PRE 75, 051304 (2007)). Restitution and time do not depend on v.
inline collision_outcome linear_dashpot_collision(double effective_mass,
                                                  const contact::linear_spring_dashpot::parameters& p,
                                                  double impact_speed) {
    require_positive("effective mass", effective_mass);
    require_positive("impact speed", impact_speed);
    const material unused{};  // the linear law reads neither material nor radius
    const contact::pair_info info{unused, unused, 1.0, effective_mass};
    const auto cache = contact::linear_spring_dashpot::make_cache(info, p);
    const double b = cache.damping / (2.0 * effective_mass);
    const double w0_squared = cache.stiffness / effective_mass;
    if (!(b * b < w0_squared)) throw invalid_parameter("restitution", "gives an overdamped linear contact");
    const double w = std::sqrt(w0_squared - b * b);
    const double t_end = (std::numbers::pi - std::atan2(2.0 * b * w, w * w - b * b)) / w;
    const double t_turn = std::atan2(w, b) / w;
    const double rate_end = std::exp(-b * t_end) * (std::cos(w * t_end) - b / w * std::sin(w * t_end));
    return {-rate_end, t_end, impact_speed / w * std::exp(-b * t_turn) * std::sin(w * t_turn)};
}

// --- Rayleigh time and time-step advice -------------------------------------------------------

/// Rayleigh-wave transit time across a particle [s]: t_R = pi R sqrt(rho / G) / (0.1631 nu + 0.8766),
/// G = E / (2 (1 + nu)) the shear modulus. The bound on dt in dense packings (dt ~ 0.1-0.3 t_R).
inline double rayleigh_time(double radius, double density, double shear_modulus, double poisson_ratio) {
    require_positive("radius", radius);
    require_positive("density", density);
    require_positive("shear modulus", shear_modulus);
    require_poisson_ratio("poisson_ratio", poisson_ratio);
    return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson_ratio + 0.8766);
}
inline double rayleigh_time(double radius, const material& m) {
    return rayleigh_time(radius, m.density, m.young_modulus / (2.0 * (1.0 + m.poisson_ratio)), m.poisson_ratio);
}

/// What the time-step advisor recommends.
struct time_step_advice {
    double contact_time;       ///< the shortest expected contact [s]
    double steps_per_contact;  ///< the resolution the advice is built on
    double recommended_dt;     ///< contact_time / steps_per_contact [s]

    /// True when dt resolves the shortest contact with fewer than `steps_per_contact` steps.
    bool too_large(double dt) const { return dt > recommended_dt * (1.0 + 1e-12); }
    /// How many steps of size dt one shortest contact takes.
    double steps_in_contact(double dt) const { return contact_time / dt; }
};

/// Default resolution. At 50 steps per contact Gear's error in e is 3e-5 with the paper's
/// a = 1.5e-6 s and 5e-4 with an a giving e = 0.8; in the contact time 1e-5 and 1.4e-4
/// (measured head-on, docs/model.md "Time step").
inline constexpr double default_steps_per_contact = 50.0;

/// Advice for the viscoelastic Hertz law. Give the pair with the shortest contact (the smallest
/// particles: t_c grows like the radius) and the largest impact speed expected (t_c falls as v^{-1/5}).
inline time_step_advice advise_time_step(const head_on_contact& c, const contact::hertz_viscoelastic::parameters& p,
                                         double max_impact_speed,
                                         double steps_per_contact = default_steps_per_contact) {
    require_positive("max impact speed", max_impact_speed);
    require_positive("steps per contact", steps_per_contact);
    const double tc = viscoelastic_collision(p.damping_time, c, max_impact_speed).contact_time;
    return {tc, steps_per_contact, tc / steps_per_contact};
}

/// Head-on collision of Hertz with a constant dashpot (contact::hertz_dashpot):
/// m x'' = -max(0, k x^{3/2} + eta x'), x(0) = 0, x'(0) = v. Fixed-step RK4 with `steps` steps per
/// elastic contact time, to where the force returns to zero (linear interpolation);
/// e = -x'/v there, the peak overlap from the step where x' changes sign (parabola). Its error,
/// halving the step, is below 1e-7 in e and t_c at the default (tests/contact/test_collision.cpp).
inline collision_outcome hertz_dashpot_collision(const head_on_contact& c, double eta, double impact_speed,
                                                 int steps = 20000) {
    require_positive("impact speed", impact_speed);
    require_non_negative("dashpot damping", eta);
    const double k = c.stiffness(), m = c.effective_mass;
    const double h = elastic_contact_time(c, impact_speed) / steps;
    const auto force = [&](double x, double v) { return k * x * std::sqrt(std::max(x, 0.0)) + eta * v; };  // unclamped
    const auto accel = [&](double x, double v) { return -force(x, v) / m; };
    double x = 0.0, v = impact_speed, t = 0.0, peak = 0.0;
    for (int n = 0; n < 100 * steps; ++n) {
        const double f0 = force(x, v), x0 = x, v0 = v;
        const double k1x = v, k1v = accel(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = accel(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = accel(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
        x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if (v0 > 0.0 && v <= 0.0) peak = std::max(peak, x0 + v0 * v0 / (v0 - v) * h * 0.5);  // vertex, to O(h^2)
        peak = std::max(peak, x);
        const double f1 = force(x, v);
        if (n > 0 && f0 > 0.0 && f1 <= 0.0) {
            // Where the force reaches zero; without a dashpot that is x = 0, where x (not x^{3/2}) is linear.
            const double s = eta > 0.0 ? f0 / (f0 - f1) : x0 / (x0 - x);
            return {-(v0 + s * (v - v0)) / impact_speed, t + s * h, peak};
        }
        t += h;
    }
    throw invalid_parameter("hertz dashpot collision", "did not end within 100 elastic contact times");
}

/// Advice for Hertz with a constant dashpot: the shortest contact from hertz_dashpot_collision.
/// (A template, so that advise_time_step(c, {a}, v) keeps meaning the viscoelastic law.)
template <class Parameters>
    requires std::same_as<Parameters, contact::hertz_dashpot::parameters>
time_step_advice advise_time_step(const head_on_contact& c, const Parameters& p, double max_impact_speed,
                                  double steps_per_contact = default_steps_per_contact) {
    require_positive("max impact speed", max_impact_speed);
    require_positive("steps per contact", steps_per_contact);
    const double tc = hertz_dashpot_collision(c, p.damping, max_impact_speed).contact_time;
    return {tc, steps_per_contact, tc / steps_per_contact};
}

/// Advice for the linear spring-dashpot law (contact time independent of speed).
inline time_step_advice advise_time_step(double effective_mass, const contact::linear_spring_dashpot::parameters& p,
                                         double steps_per_contact = default_steps_per_contact) {
    require_positive("steps per contact", steps_per_contact);
    const double tc = linear_dashpot_collision(effective_mass, p, 1.0).contact_time;
    return {tc, steps_per_contact, tc / steps_per_contact};
}

/// The same for a head-on contact (its effective mass; the speed does not enter), the form
/// assess_time_step asks every normal law for. (A template, as the dashpot's.)
template <class Parameters>
    requires std::same_as<Parameters, contact::linear_spring_dashpot::parameters>
time_step_advice advise_time_step(const head_on_contact& c, const Parameters& p, double max_impact_speed,
                                  double steps_per_contact = default_steps_per_contact) {
    require_positive("max impact speed", max_impact_speed);
    return advise_time_step(c.effective_mass, p, steps_per_contact);
}

}  // namespace talus::theory
