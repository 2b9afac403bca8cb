#pragma once
// The programs' time-step check (intruder, phase_diagram; docs/robustness.md, "The intruder
// program"): theory::assess_time_step on a bed, before any time is spent on it.
//
// - dt not shorter than the shortest contact itself: refused, even with --force (contacts would be
//   skipped, not resolved);
// - fewer than 50 steps per contact: refused unless --force (then a warning);
// - beyond the integrator's damping stability limit: a warning.
// Every refusal names the recommended dt.

#include <talus/core/error.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/intruder.hpp>
#include <talus/theory/time_step.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace talus_programs {

namespace intruder = talus::intruder;

/// The bed `spec` will prepare, reduced to what the contact times depend on: two of its smallest
/// possible discs (diameter d (1 - spread); two, so that the check pairs the discs with each
/// other), the intruder, the materials and the walls. Checking it before preparing refuses a bad
/// dt in milliseconds instead of after minutes of settling; the prepared bed's discs are no
/// smaller, so its contacts are no shorter.
inline intruder::bed planned_bed(const intruder::constants& ph, const intruder::bed_spec& spec) {
    intruder::bed b;
    b.width = spec.width * ph.mean_diameter;
    const double disc = 0.5 * ph.mean_diameter * (1.0 - ph.diameter_spread);
    b.intruder = b.particles.add(Eigen::Vector2d(0.5 * b.width, ph.intruder_radius()), ph.intruder_radius(),
                                 ph.intruder_density, intruder::intruder_material, ph.body);
    for (int k = 1; k <= 2; ++k)
        b.particles.add(Eigen::Vector2d(3 * k * disc, disc), disc, ph.bed_density, intruder::bed_material, ph.body);
    return b;
}

inline std::string short_number(double v) {
    return talus::format_significant(v, 3);
}

/// Checks `dt` on bed `b` at impact speed max(1 m/s, `max_amplitude`) (the intruder hits discs at
/// up to its peak speed; discs hit each other more slowly). Throws talus::invalid_parameter("--dt", ...);
/// returns the warning lines.
template <class Simulation>
std::vector<std::string> check_time_step(const intruder::constants& ph, const intruder::bed& b, double dt,
                                         double max_amplitude, bool force) {
    auto sim = intruder::make_simulation<Simulation>(ph, b.width);  // the contacts are what is checked, not the drive
    sim.particles() = b.particles;
    const auto report = talus::theory::assess_time_step(sim, dt, std::max(1.0, std::abs(max_amplitude)));
    if (!(dt < report.contact_time))
        throw talus::invalid_parameter(
            "--dt", short_number(dt) + " s is not shorter than the shortest contact itself (t_c = " +
                        short_number(report.contact_time) + " s at impact speed " + short_number(report.impact_speed) +
                        " m/s), not even with --force: recommended dt <= " + short_number(report.recommended_dt) +
                        " s");
    std::vector<std::string> notes;
    if (report.too_large()) {
        if (!force) throw talus::invalid_parameter("--dt", report.refusal() + " (--force runs it anyway)");
        notes.push_back("warning: --force: " + report.refusal());
    }
    if (report.beyond_damping_limit()) notes.push_back("warning: " + report.warning());
    return notes;
}

}  // namespace talus_programs
