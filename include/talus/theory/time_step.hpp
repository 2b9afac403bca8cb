#pragma once
/// \file
/// Is a time step safe for a simulation? Two criteria (docs/model.md, "Time step"):
///
/// 1. Contact resolution (refused when violated): the shortest expected contact, the head-on
///    collision of the smallest particles of each pair of materials present (a material of one
///    particle, a lone intruder, not with itself; each against the wall) at the largest expected
///    impact speed, by `advise_time_step` of theory/hertz.hpp,
///    must get at least `steps_per_contact` steps (default 50).
/// 2. Damping stability (warned about): a viscous tangential force gamma_t v_t makes the
///    spin of neighbouring particles decay at lambda = 2 z gamma_t r^2 / I (z loaded contacts;
///    5 z gamma_t / m for spheres), and an integrator is stable only for lambda dt below its limit
///    for x'' = -lambda x', which it states as `damping_stability_limit` (0.164 for the 6-value
///    Gear corrector, 2.785 for RK4, 2.0 for velocity Verlet; tests/integrate/test_gear.cpp measures them).
///    The paper's gamma_t = 10 N s/m at dt = 1e-6 s is beyond Gear's limit (5.5e-7 s for its
///    smallest discs): spurious rotation, not a blow-up.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/theory/hertz.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace talus::theory {

/// The largest stable lambda dt of `Integrator` for x'' = -lambda x', as the integrator states it
/// (`Integrator::damping_stability_limit`); 0 when it states none (not known).
template <class Integrator>
constexpr double damping_stability_limit() {
    if constexpr (requires { Integrator::damping_stability_limit; }) return Integrator::damping_stability_limit;
    else return 0.0;
}

/// What `assess_time_step` found.
struct time_step_report {
    double dt = 0.0;
    double contact_time = 0.0;       ///< shortest expected contact [s]
    double steps_per_contact = 0.0;  ///< the resolution required
    double recommended_dt = 0.0;     ///< contact_time / steps_per_contact [s]
    double impact_speed = 0.0;       ///< the largest expected impact speed used [m/s]
    double damping_rate = 0.0;       ///< lambda = 2 z gamma_t r^2 / I [1/s]; 0 without tangential damping
    double stability_limit = 0.0;    ///< the integrator's largest stable lambda dt (0: not known)
    double damping_limit_dt = std::numeric_limits<double>::infinity();  ///< stability_limit / lambda [s]
    double tangential_damping = 0.0;                                    ///< the largest gamma_t [N s/m]
    double smallest_radius = 0.0;  ///< of the particle with the largest r^2 / I [m]
    int loaded_contacts = 4;       ///< z
    std::string integrator;

    /// dt resolves the shortest contact with fewer than steps_per_contact steps.
    bool too_large() const { return dt > recommended_dt * (1.0 + 1e-12); }
    /// dt is beyond the integrator's stability limit under the tangential damping.
    bool beyond_damping_limit() const { return dt >= damping_limit_dt; }

    /// One line: why dt is refused, with the recommended dt.
    std::string refusal() const {
        return number(dt) + " s resolves the shortest contact (t_c = " + number(contact_time) + " s at impact speed " +
               number(impact_speed) + " m/s) with " + number(contact_time / dt) + " steps, fewer than " +
               number(steps_per_contact) + ": recommended dt <= " + number(recommended_dt) + " s";
    }
    /// One line: the damping stability criterion and how dt compares with it.
    std::string warning() const {
        return integrator + " is unstable under the viscous tangential force for dt >= " + number(stability_limit) +
               " / lambda = " + number(damping_limit_dt) +
               " s, lambda = 2 z gamma_t r^2 / I = " + number(damping_rate) +
               " 1/s (z = " + std::to_string(loaded_contacts) +
               " loaded contacts, gamma_t = " + number(tangential_damping) +
               " N s/m, smallest particle r = " + number(smallest_radius) + " m); dt = " + number(dt) +
               " s: expect spurious rotation (chatter bounded by the Coulomb cap)";
    }

private:
    static std::string number(double v) { return format_significant(v, 3); }
};

/// Assesses `dt` for `sim` (particles added, materials and pair parameters set): see the file
/// comment. `max_impact_speed` [m/s]: the fastest approach expected (contacts are shorter when faster).
template <class Sim>
time_step_report assess_time_step(const Sim& sim, double dt, double max_impact_speed,
                                  double steps_per_contact = default_steps_per_contact, int loaded_contacts = 4) {
    using Normal = typename Sim::contact_type::normal;
    static_assert(
        requires(const head_on_contact& c, const typename Normal::parameters& p, double v) {
            { advise_time_step(c, p, v, v) } -> std::same_as<time_step_advice>;
        },
        "assess_time_step: the normal law has no advise_time_step(head_on_contact, parameters, impact speed, "
        "steps per contact) (theory/hertz.hpp has those of hertz_viscoelastic, hertz_dashpot and "
        "linear_spring_dashpot): write one for it");
    require_positive("dt", dt);
    require_positive("max impact speed", max_impact_speed);
    require_positive("steps per contact", steps_per_contact);
    if (loaded_contacts < 1) throw invalid_parameter("loaded contacts", "must be at least 1");
    const auto& p = sim.particles();
    const auto& mats = sim.materials();
    const auto& table = sim.interactions();
    if (p.empty()) throw invalid_parameter("particles", "none to assess the time step for");
    if (table.size() != mats.size())
        throw invalid_parameter("interactions", "pair table size differs from the material count");

    // The smallest particle of each material present, and how many there are (a material of one
    // particle, such as a lone intruder, has no contact with itself).
    std::vector<std::size_t> smallest(mats.size(), p.size()), count(mats.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto m = p.material[i];
        if (m >= mats.size()) throw invalid_parameter("particle material", "index out of range");
        ++count[m];
        if (smallest[m] == p.size() || p.radius[i] < p.radius[smallest[m]]) smallest[m] = i;
    }
    time_step_report r;
    r.dt = dt;
    r.steps_per_contact = steps_per_contact;
    r.impact_speed = max_impact_speed;
    r.loaded_contacts = loaded_contacts;
    r.integrator = std::string(Sim::integrator_type::name());
    const auto contact_time = [&](const head_on_contact& c, std::size_t a, std::size_t b) {
        return advise_time_step(c, table(a, b).normal, max_impact_speed, steps_per_contact).contact_time;
    };
    r.contact_time = std::numeric_limits<double>::infinity();
    const std::size_t wall = sim.boundary().wall_material();
    for (std::size_t a = 0; a < mats.size(); ++a) {
        if (smallest[a] == p.size()) continue;
        const std::size_t i = smallest[a];
        for (std::size_t b = a; b < mats.size(); ++b) {
            if (smallest[b] == p.size() || (b == a && count[a] < 2)) continue;
            const std::size_t j = smallest[b];
            r.contact_time = std::min(
                r.contact_time,
                contact_time(pair_contact(mats[a], p.radius[i], p.mass[i], mats[b], p.radius[j], p.mass[j]), a, b));
        }
        if (sim.boundary().wall_count() > 0 && wall < mats.size())
            r.contact_time = std::min(r.contact_time,
                                      contact_time(wall_contact(mats[a], p.radius[i], p.mass[i], mats[wall]), a, wall));
    }
    r.recommended_dt = r.contact_time / steps_per_contact;

    // The fastest spin decay: lambda = 2 z gamma_t r^2 / I, gamma_t of the particle's own material pair.
    if constexpr (requires { table(0, 0).tangential.damping; }) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double gamma = table(p.material[i], p.material[i]).tangential.damping;
            const double lambda = 2.0 * loaded_contacts * gamma * p.radius[i] * p.radius[i] * p.inverse_inertia[i];
            if (lambda > r.damping_rate) {
                r.damping_rate = lambda;
                r.tangential_damping = gamma;
                r.smallest_radius = p.radius[i];
            }
        }
    }
    r.stability_limit = damping_stability_limit<typename Sim::integrator_type>();
    if (r.damping_rate > 0.0 && r.stability_limit > 0.0) r.damping_limit_dt = r.stability_limit / r.damping_rate;
    return r;
}

/// Throws talus::invalid_parameter("dt", report.refusal()) when dt is too large for the contacts.
inline void require_time_step(const time_step_report& report) {
    if (report.too_large()) throw invalid_parameter("dt", report.refusal());
}

}  // namespace talus::theory
