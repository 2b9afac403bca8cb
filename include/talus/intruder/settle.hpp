#pragma once
// The settling stages of bed preparation: an undriven simulation run in chunks of simulated time,
// its kinetic energy checked after each, until it is at rest (optionally quenched) or for a set time.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/intruder/bed_spec.hpp>
#include <talus/intruder/system.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

namespace talus::intruder {

/// Progress of a settling stage, for a progress line.
struct settle_progress {
    std::string_view stage;
    double time;                         ///< simulated time in this stage [s]
    double kinetic_energy_per_particle;  ///< [J]
    double target;                       ///< the stage ends below this [J]
    std::uint64_t steps;                 ///< steps in this stage
};
using settle_observer = std::function<void(const settle_progress&)>;

namespace detail {

inline void require_finite_energy(double energy_per_particle, std::string_view stage, double time) {
    if (!std::isfinite(energy_per_particle))
        throw simulation_failure("bed preparation (" + std::string(stage) +
                                 "): non-finite kinetic energy at t = " + format_rounded(time) + " s");
}

/// The loop every bed stage runs: `check_every` of simulated time at a time (the last chunk cut
/// at `total` steps), the kinetic energy per particle reported (`target` beside it) and checked
/// finite after each chunk; `keep_going(energy)` false ends it. Returns the steps taken.
template <class Undriven, class KeepGoing>
std::uint64_t chunked_stage(Undriven& sim, double dt, double check_every, std::uint64_t total, double target,
                            std::string_view stage, const settle_observer& observe, KeepGoing&& keep_going) {
    sim.initialize(dt);
    const auto check = static_cast<std::uint64_t>(std::max(1.0, std::round(check_every / dt)));
    const double n = static_cast<double>(sim.particles().size());
    std::uint64_t steps = 0;
    while (steps < total) {
        const std::uint64_t chunk = std::min(check, total - steps);
        sim.run(chunk);
        steps += chunk;
        const double e = sim.kinetic_energy() / n;
        if (observe) observe({stage, sim.time(), e, target, steps});
        require_finite_energy(e, stage, sim.time());
        if (!keep_going(e)) break;
    }
    return steps;
}

}  // namespace detail

/// Runs an undriven simulation until the kinetic energy per particle is below `target` at a check
/// at or after `min_time`. With `quench`, a check at which the energy has fallen since the last
/// one (the motion has passed its potential minimum) sets all velocities to zero: quenched
/// dynamics, a descent to the nearest equilibrium; the stage then also needs `quiet_time`
/// without a quench, because just after one the energy is small even far from equilibrium (a
/// tall soft bed has modes of period ~0.1 s). Returns the steps taken. Throws
/// simulation_failure when the energy is not finite or the stage exceeds `max_time`.
template <class Undriven>
std::uint64_t settle_stage(Undriven& sim, double dt, double target, double min_time, double max_time,
                           double check_every, bool quench, std::string_view stage, const settle_observer& observe,
                           double quiet_time = 0.0) {
    double previous = 0.0;
    double last_quench = 0.0;
    return detail::chunked_stage(
        sim, dt, check_every, std::numeric_limits<std::uint64_t>::max(), target, stage, observe, [&](double e) {
            if (e < target && sim.time() >= min_time * (1.0 - 1e-12) &&
                (!quench || sim.time() - last_quench >= quiet_time * (1.0 - 1e-12)))
                return false;
            if (sim.time() > max_time)
                throw simulation_failure("bed preparation (" + std::string(stage) +
                                         "): kinetic energy per particle still " + format_rounded(e) + " J after " +
                                         format_rounded(sim.time()) + " s simulated (target " + format_rounded(target) +
                                         " J)");
            if (quench && e < previous) {
                auto& p = sim.particles();
                for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i].setZero(), p.angular_velocity[i] = 0.0;
                sim.initialize(dt, sim.time());
                last_quench = sim.time();
                previous = 0.0;
            } else {
                previous = e;
            }
            return true;
        });
}

/// Runs an undriven simulation for `duration` of simulated time at `dt`, whatever its energy
/// (progress with target 0). Returns the steps taken. Throws simulation_failure when the energy
/// is not finite.
template <class Undriven>
std::uint64_t timed_stage(Undriven& sim, double dt, double duration, double check_every, std::string_view stage,
                          const settle_observer& observe) {
    const auto total = static_cast<std::uint64_t>(std::max(1.0, std::round(duration / dt)));
    return detail::chunked_stage(sim, dt, check_every, total, 0.0, stage, observe, [](double) { return true; });
}

namespace detail {

/// `ph` with every friction coefficient zero (the relaxation's law).
inline constants without_friction(constants ph) {
    ph.friction_bed = ph.friction_intruder = ph.friction_wall = 0.0;
    return ph;
}

/// The law of the relaxations: without friction, or the paper's (spec.paper_law_throughout).
inline constants relaxation_law(const constants& ph, const bed_spec& spec) {
    return spec.paper_law_throughout ? ph : without_friction(ph);
}

/// The quenched relaxation (relax_dt, relax_energy, relax_quiet_time); the spins are dropped
/// first, since without friction nothing can change them (and with it they would only be damped).
/// With a friction settle time: that long of the paper's law, unquenched, spins kept.
template <class Undriven>
std::uint64_t relax(Undriven& sim, const bed_spec& spec, std::string_view stage, const settle_observer& observe) {
    if (spec.friction_settle_time > 0.0)
        return timed_stage(sim, spec.relax_dt, spec.friction_settle_time, spec.check_every, stage, observe);
    for (auto& w : sim.particles().angular_velocity) w = 0.0;
    return settle_stage(sim, spec.relax_dt, spec.relax_energy, 0.0, spec.max_stage_time, spec.check_every, true, stage,
                        observe, spec.relax_quiet_time);
}

/// The paper's rest check: check_time at check_dt with the paper's parameters, then the kinetic
/// energy per particle below rest_energy (with a friction settle time: no criterion).
template <class Undriven>
std::uint64_t rest_check(Undriven& sim, const bed_spec& spec, const settle_observer& observe) {
    if (spec.friction_settle_time > 0.0)
        return timed_stage(sim, spec.check_dt, spec.check_time, std::min(spec.check_every, spec.check_time),
                           "rest check", observe);
    return settle_stage(sim, spec.check_dt, spec.rest_energy, spec.check_time, spec.max_stage_time,
                        std::min(spec.check_every, spec.check_time), false, "rest check", observe);
}

}  // namespace detail

}  // namespace talus::intruder
