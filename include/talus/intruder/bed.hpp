#pragma once
// Bed preparation: deposit polydisperse discs on a jittered lattice, settle them under gravity,
// cut a hole at the target depth below the free surface for the intruder, settle again, and
// check rest at the paper's parameters. The protocol and its reasons: docs/intruder.md.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/particles.hpp>
#include <talus/intruder/system.hpp>
#include <talus/intruder/random.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace talus::intruder {

/// What bed to build and how. Lengths marked "in d" are multiples of the mean diameter.
struct bed_spec {
    std::size_t particles = 20000;  ///< bed discs (the intruder comes on top of these)
    double width = 200.0;           ///< container width, in d
    double depth = 37.0;            ///< intruder centre below the free surface, in d
    double depth_tolerance = 0.5;   ///< accepted |depth - target|, in d
    double intruder_x = -1.0;       ///< intruder centre from the left wall, in d; < 0: the middle
    std::uint64_t seed = 1;

    // --- the protocol (docs/intruder.md) -------------------------------------------------
    double lattice_spacing = 1.25;        ///< nearest-neighbour distance of the deposit lattice, in d
    double deposit_speed = 0.2;           ///< random deposit velocities, uniform in a disc of this radius [m/s]
    double settle_damping_time = 3e-4;    ///< a while pouring and relaxing (the paper's a afterwards) [s]
    double pour_tangential_damping = 0.5; ///< gamma_t while pouring, so that pour_dt is stable [N s/m]
    double pour_dt = 4e-6;                ///< time step of the pour [s]
    double pour_energy = 1e-7;            ///< kinetic energy per particle that ends the pour: collapse over [J]
    double relax_dt = 1e-5;               ///< time step of the frictionless, quenched relaxation [s]
    double relax_energy = 1e-17;          ///< kinetic energy per particle that ends the relaxation ... [J]
    double relax_quiet_time = 0.05;       ///< ... after this long without a quench (slow modes of a tall bed) [s]
    double rest_energy = 1e-15;           ///< rest: kinetic energy per particle below this (the paper's) [J]
    double check_dt = 4e-7;               ///< time step of the rest check at the paper's parameters [s]
    double check_time = 0.05;             ///< how long the rest check runs [s]
    double max_stage_time = 30.0;         ///< simulated time a stage may take before the bed is declared unsettleable [s]
    double check_every = 1e-3;            ///< simulated time between kinetic-energy checks [s]
    double surface_column = 2.0;          ///< column width of the free-surface definition, in d
    /// Pour and relax with the paper's law (its friction and gamma_t) instead of pouring with
    /// pour_tangential_damping and relaxing without friction: a friction-prepared bed. The
    /// simulation type must then be stable at the paper's gamma_t at pour_dt and relax_dt
    /// (verlet-implicit is; Gear is not, docs/model.md).
    bool paper_law_throughout = false;
    /// With paper_law_throughout and > 0: every relaxation is this long under the paper's friction
    /// and gamma_t (damping time settle_damping_time), unquenched, and ends there whatever its
    /// energy; the rest check runs check_time without a criterion (the report's metrics give the
    /// energy). The paper's law never meets relax_energy (it creeps towards a frictionless
    /// equilibrium), so this is the bed the paper's law makes in a given time: friction-poured,
    /// still creeping, its creep measured by the runs' undriven controls [s].
    double friction_settle_time = 0.0;
    int max_placement_attempts = 4;
    int threads = 1;                      ///< worker threads (results do not depend on it)

    /// The protocol above is set for the paper's E = 5 MPa. A stiffer material has a shorter
    /// contact time, t_c ~ E^(-2/5), and the same damping time gives it a lower restitution
    /// (beta = a (k/m)^(2/5) v^(1/5), k ~ E; docs/model.md). For E > 5 MPa this scales pour_dt,
    /// relax_dt, check_dt and settle_damping_time by (5 MPa / E)^(2/5), so that every settling
    /// collision takes as many steps and loses as much energy as at 5 MPa; a softer one keeps them.
    void scale_to_young_modulus(double young_modulus) {
        require_positive("young modulus", young_modulus);
        constexpr double reference_modulus = 5e6;
        if (young_modulus <= reference_modulus) return;
        const double factor = std::pow(reference_modulus / young_modulus, 0.4);
        pour_dt *= factor;
        relax_dt *= factor;
        check_dt *= factor;
        settle_damping_time *= factor;
    }

    void validate() const {
        if (particles == 0) throw invalid_parameter("particles", "must be positive");
        if (particles > 50'000'000) throw invalid_parameter("particles", "at most 50000000");
        require_positive("width", width);
        require_positive("depth", depth);
        require_positive("depth tolerance", depth_tolerance);
        require_finite("intruder x", intruder_x);
        if (!(lattice_spacing > 1.0)) throw invalid_parameter("lattice spacing", "must exceed 1 (in d)");
        require_non_negative("deposit speed", deposit_speed);
        require_positive("settle damping time", settle_damping_time);
        require_positive("pour tangential damping", pour_tangential_damping);
        require_positive("pour dt", pour_dt);
        require_positive("pour energy", pour_energy);
        require_positive("relax dt", relax_dt);
        require_positive("relax energy", relax_energy);
        require_non_negative("relax quiet time", relax_quiet_time);
        require_positive("rest energy", rest_energy);
        require_positive("check dt", check_dt);
        require_positive("check time", check_time);
        require_positive("max stage time", max_stage_time);
        require_positive("check every", check_every);
        require_positive("surface column", surface_column);
        require_non_negative("friction settle time", friction_settle_time);
        if (friction_settle_time > 0.0 && !paper_law_throughout)
            throw invalid_parameter("friction settle time", "times the paper's law: needs paper_law_throughout");
        if (max_placement_attempts < 1) throw invalid_parameter("max placement attempts", "must be at least 1");
        if (threads < 1) throw invalid_parameter("threads", "must be at least 1");
    }
};

/// A bed: the particles (the intruder among them) in the container [0, width] x [0, inf).
struct bed {
    particle_set<space2> particles;
    std::size_t intruder = std::numeric_limits<std::size_t>::max();  ///< index, or max() for none
    double width = 0.0;                                                ///< [m]

    bool has_intruder() const noexcept { return intruder < particles.size(); }
};

/// Free surface: split the width into columns of about `column` metres; in each, take the top
/// (y + r) of the highest particle whose centre lies in it; average over the columns that hold
/// one. The intruder (index `skip`) is left out. Returns the height above the floor [m].
inline double free_surface(const particle_set<space2>& p, double width, double column,
                           std::size_t skip = std::numeric_limits<std::size_t>::max()) {
    require_positive("width", width);
    require_positive("surface column", column);
    const auto columns = static_cast<std::size_t>(std::max(1.0, std::round(width / column)));
    const double w = width / static_cast<double>(columns);
    std::vector<double> top(columns, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (i == skip) continue;
        const double x = p.position[i].x();
        auto c = static_cast<std::ptrdiff_t>(std::floor(x / w));
        c = std::clamp<std::ptrdiff_t>(c, 0, static_cast<std::ptrdiff_t>(columns) - 1);
        top[static_cast<std::size_t>(c)] = std::max(top[static_cast<std::size_t>(c)], p.position[i].y() + p.radius[i]);
    }
    double sum = 0.0;
    std::size_t used = 0;
    for (double t : top)
        if (std::isfinite(t)) sum += t, ++used;
    return used ? sum / static_cast<double>(used) : 0.0;
}

/// Heights and energies that describe a bed.
struct bed_metrics {
    std::size_t bed_particles = 0;        ///< discs, intruder excluded
    double width = 0.0;                   ///< [m]
    double free_surface = 0.0;            ///< free-surface height above the floor [m]
    double bed_height = 0.0;              ///< = free_surface (the floor is at y = 0) [m]
    double intruder_x = 0.0, intruder_y = 0.0;  ///< intruder centre [m]
    double depth = 0.0;                   ///< free_surface - intruder_y [m]
    double kinetic_energy_per_particle = 0.0;  ///< translation + rotation, intruder included [J]
    double packing_fraction = 0.0;        ///< disc area / (width x bed height), intruder included
};

inline bed_metrics measure(const bed& b, double column) {
    bed_metrics m;
    const auto& p = b.particles;
    m.width = b.width;
    m.bed_particles = p.size() - (b.has_intruder() ? 1 : 0);
    m.free_surface = free_surface(p, b.width, column, b.intruder);
    m.bed_height = m.free_surface;
    double area = 0.0, energy = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        area += std::numbers::pi * p.radius[i] * p.radius[i];
        energy += p.kinetic_energy(i);
    }
    m.kinetic_energy_per_particle = p.size() ? energy / static_cast<double>(p.size()) : 0.0;
    m.packing_fraction = m.bed_height > 0.0 ? area / (b.width * m.bed_height) : 0.0;
    if (b.has_intruder()) {
        m.intruder_x = p.position[b.intruder].x();
        m.intruder_y = p.position[b.intruder].y();
        m.depth = m.free_surface - m.intruder_y;
    }
    return m;
}

/// Progress of a settling stage, for a progress line.
struct settle_progress {
    std::string_view stage;
    double time;                          ///< simulated time in this stage [s]
    double kinetic_energy_per_particle;   ///< [J]
    double target;                        ///< the stage ends below this [J]
    std::uint64_t steps;                  ///< steps in this stage
};
using settle_observer = std::function<void(const settle_progress&)>;

/// Summary of a preparation.
struct preparation_report {
    bed_metrics metrics;
    double settle_time = 0.0;       ///< simulated time of all stages [s]
    std::uint64_t settle_steps = 0;
    int placement_attempts = 0;
    std::size_t moved_discs = 0;    ///< discs cut out for the intruder and poured back on top
    std::vector<double> depth_errors;  ///< depth - target after each placement attempt's relaxation [m]
    double wall_seconds = 0.0;
};

namespace detail {

/// Nearest-neighbour spacing s of a triangular lattice: rows s sqrt(3)/2 apart, odd rows shifted
/// by s/2. Disc i is jittered by up to (s - d_i)/2, so no two discs overlap and none crosses a wall.
inline void deposit_lattice(particle_set<space2>& p, const std::vector<double>& diameters, const constants& ph,
                            double width, double bottom, double spacing, double speed, random_source& rng) {
    const double s = spacing;
    const double row_height = s * std::sqrt(3.0) / 2.0;
    const auto even = static_cast<std::size_t>(std::floor(width / s));
    const auto odd = static_cast<std::size_t>(std::floor((width - 0.5 * s) / s));
    if (even == 0 || odd == 0) throw invalid_parameter("width", "narrower than two lattice spacings");
    std::size_t row = 0, column = 0;
    for (double d : diameters) {
        const std::size_t per_row = row % 2 ? odd : even;
        if (column == per_row) column = 0, ++row;
        const double x0 = (row % 2 ? s : 0.5 * s) + static_cast<double>(column) * s;
        const double y0 = bottom + 0.5 * s + static_cast<double>(row) * row_height;
        const Eigen::Vector2d jitter = rng.in_disc<Eigen::Vector2d>(0.5 * (s - d));
        const Eigen::Vector2d v = rng.in_disc<Eigen::Vector2d>(speed);
        p.add(Eigen::Vector2d(x0, y0) + jitter, 0.5 * d, ph.bed_density, bed_material, ph.body, v);
        ++column;
    }
}

inline double highest_top(const particle_set<space2>& p) {
    double top = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].y() + p.radius[i]);
    return top;
}

/// The particles whose `keep` flag is set, in order, with ids renumbered 0, 1, ...
inline particle_set<space2> kept(const particle_set<space2>& from, const std::vector<char>& keep) {
    particle_set<space2> p = from;
    p.for_each_array([&](auto& a) {
        std::size_t w = 0;
        for (std::size_t i = 0; i < a.size(); ++i)
            if (keep[i]) a[w++] = a[i];
        a.resize(w);
    });
    for (std::size_t i = 0; i < p.size(); ++i) p.id[i] = static_cast<std::uint32_t>(i);
    return p;
}

/// The intruder's hole: its centre y at x_c and the discs cut out for it (those overlapping the
/// intruder's disc there). The cut discs go back on top and raise the surface by their area /
/// (packing x width) = `cover_area`, so y = base + cut area(y) / cover_area, and the cut area
/// depends on y: iterated until y moves less than 1e-3 d (damped after 8 passes, which breaks a
/// cycle between two cuts; at most 32). The cut is always the one at the returned y, so the
/// intruder there overlaps no kept disc: in a narrow bed the raise is several d and successive
/// guesses differ by more than R (docs/intruder.md).
struct intruder_hole {
    double y = 0.0;
    std::vector<char> cut;  ///< per disc of the pile
};
inline intruder_hole cut_hole(const particle_set<space2>& pile, double x_c, double base, double R, double cover_area,
                              double d) {
    constexpr int max_passes = 32, damped_after = 8;
    intruder_hole hole{base, std::vector<char>(pile.size(), 0)};
    for (int pass = 0;; ++pass) {
        double cut_area = 0.0;
        for (std::size_t i = 0; i < pile.size(); ++i) {
            const double reach = R + pile.radius[i];
            hole.cut[i] = (pile.position[i] - Eigen::Vector2d(x_c, hole.y)).squaredNorm() < reach * reach;
            if (hole.cut[i]) cut_area += std::numbers::pi * pile.radius[i] * pile.radius[i];
        }
        const double next = base + cut_area / cover_area;
        if (std::abs(next - hole.y) <= 1e-3 * d || pass + 1 == max_passes) return hole;  // the offset corrects the rest
        hole.y = pass < damped_after ? next : 0.5 * (hole.y + next);
    }
}

inline void require_finite_energy(double energy_per_particle, std::string_view stage, double time) {
    if (!std::isfinite(energy_per_particle))
        throw simulation_failure("bed preparation (" + std::string(stage) + "): non-finite kinetic energy at t = " +
                                 format_rounded(time) + " s");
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
    return detail::chunked_stage(sim, dt, check_every, std::numeric_limits<std::uint64_t>::max(), target, stage, observe,
                                 [&](double e) {
        if (e < target && sim.time() >= min_time * (1.0 - 1e-12) &&
            (!quench || sim.time() - last_quench >= quiet_time * (1.0 - 1e-12)))
            return false;
        if (sim.time() > max_time)
            throw simulation_failure("bed preparation (" + std::string(stage) + "): kinetic energy per particle still " +
                                     format_rounded(e) + " J after " + format_rounded(sim.time()) +
                                     " s simulated (target " + format_rounded(target) + " J)");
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

/// One settling stage of `b` in an undriven `Simulation` with contact law `law` and damping time
/// `damping_time`: `stage(sim)` runs it and returns its steps; steps and simulated time go to `report`.
template <class Simulation, class Stage>
void settle_in(bed& b, const constants& law, double damping_time, int threads, preparation_report& report, Stage&& stage) {
    auto sim = make_simulation<undriven_t<Simulation>>(law, b.width, drive::none{}, damping_time);
    sim.particles() = std::move(b.particles);
    sim.set_threads(threads);
    report.settle_steps += stage(sim);
    report.settle_time += sim.time();
    b.particles = std::move(sim.particles());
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
        return timed_stage(sim, spec.check_dt, spec.check_time, std::min(spec.check_every, spec.check_time), "rest check",
                           observe);
    return settle_stage(sim, spec.check_dt, spec.rest_energy, spec.check_time, spec.max_stage_time,
                        std::min(spec.check_every, spec.check_time), false, "rest check", observe);
}

}  // namespace detail

/// Refuses a bed spec that cannot work before any time is spent: bad values, an intruder within
/// 1 d of a wall, a depth outside the expected bed (packing fraction about 0.82).
inline void check_bed_spec(const constants& ph, const bed_spec& spec) {
    ph.validate();
    spec.validate();
    const double d = ph.mean_diameter;
    const double width = spec.width * d;
    const double R = ph.intruder_radius();
    const double x_c = spec.intruder_x < 0.0 ? 0.5 * width : spec.intruder_x * d;
    if (x_c - R < d || x_c + R > width - d)
        throw invalid_parameter("intruder x", "the intruder must sit at least 1 d from both walls (width " +
                                                   format_rounded(spec.width) + " d)");
    const double disc_area = std::numbers::pi / 4.0 * d * d * (1.0 + ph.diameter_spread * ph.diameter_spread / 3.0);
    const double expected_height = static_cast<double>(spec.particles) * disc_area / (0.82 * width);
    if (expected_height - R - 2.0 * d < R + d) {
        // No depth fits (the range below would be empty): too few discs for the width.
        const double needed_height = std::max(spec.depth * d, R + d) + R + 2.0 * d;
        const double needed = std::ceil(needed_height * 0.82 * width / disc_area);
        throw invalid_parameter("particles", std::to_string(spec.particles) + " discs fill a " + format_rounded(spec.width) +
                                                 " d wide box only about " + format_rounded(expected_height / d) +
                                                 " d high, no depth fits the intruder: at least " +
                                                 format_rounded(needed) + " discs (a bed about " +
                                                 format_rounded(needed_height / d) + " d high)");
    }
    if (spec.depth * d < R + d || spec.depth * d > expected_height - R - 2.0 * d)
        throw invalid_parameter("depth", "target " + format_rounded(spec.depth) + " d does not fit a bed about " +
                                              format_rounded(expected_height / d) + " d high: it must lie in [" +
                                              format_rounded((R + d) / d) + ", " +
                                              format_rounded((expected_height - R - 2.0 * d) / d) + "] d");
}

/// Prepares a bed by the protocol of docs/intruder.md with the simulation type `Simulation`
/// (its contact law and integrator; the drive is off while settling).
template <class Simulation>
std::pair<bed, preparation_report> prepare_bed(const constants& ph, const bed_spec& spec,
                                               const settle_observer& observe = {}) {
    const auto wall_start = std::chrono::steady_clock::now();
    check_bed_spec(ph, spec);
    const double d = ph.mean_diameter;
    const double width = spec.width * d;
    const double R = ph.intruder_radius();
    const double x_c = spec.intruder_x < 0.0 ? 0.5 * width : spec.intruder_x * d;

    random_source rng(spec.seed);
    std::vector<double> diameters(spec.particles);
    for (double& di : diameters) di = d * rng.uniform(1.0 - ph.diameter_spread, 1.0 + ph.diameter_spread);
    const double spacing = spec.lattice_spacing * d;
    if (spacing < *std::max_element(diameters.begin(), diameters.end()))
        throw invalid_parameter("lattice spacing", "smaller than the largest diameter");

    preparation_report report;
    constants pouring = ph;
    if (!spec.paper_law_throughout) pouring.tangential_damping = spec.pour_tangential_damping;
    const constants relaxing = detail::relaxation_law(ph, spec);
    auto relax = [&](bed& b) {
        detail::settle_in<Simulation>(b, relaxing, spec.settle_damping_time, spec.threads, report,
                                      [&](auto& sim) { return detail::relax(sim, spec, "relax", observe); });
    };

    // 1. Deposit the discs and let them come to rest.
    bed pile;
    pile.width = width;
    pile.particles.reserve(spec.particles + 1);
    detail::deposit_lattice(pile.particles, diameters, ph, width, 0.0, spacing, spec.deposit_speed, rng);
    detail::settle_in<Simulation>(pile, pouring, spec.settle_damping_time, spec.threads, report, [&](auto& sim) {
        return settle_stage(sim, spec.pour_dt, spec.pour_energy, 0.0, spec.max_stage_time, spec.check_every, false,
                            "pour", observe);
    });
    relax(pile);

    const double column = spec.surface_column * d;
    const double surface0 = free_surface(pile.particles, width, column);
    if (spec.depth * d > surface0 - R - d)
        throw invalid_parameter("depth", "target " + format_rounded(spec.depth) + " d does not fit the settled bed (" +
                                              format_rounded(surface0 / d) + " d high)");
    const double packing = [&] {
        double a = 0.0;
        for (double r : pile.particles.radius) a += std::numbers::pi * r * r;
        return a / (width * surface0);
    }();

    // 2. Cut a hole for the intruder, pour the cut discs back on top, settle; correct and retry
    //    from the pile if the intruder does not land within tolerance.
    const double target = spec.depth * d;
    double offset = 0.0;  // learnt correction of the centre height
    bed placed;
    std::optional<bed> fallback;  // see below
    double fallback_error = 0.0;
    std::size_t fallback_moved = 0;
    for (int attempt = 1;; ++attempt) {
        report.placement_attempts = attempt;
        const auto [y_c, cut] = detail::cut_hole(pile.particles, x_c, surface0 - target + offset, R, packing * width, d);
        std::vector<double> moved;
        std::vector<char> keep(cut.size());
        for (std::size_t i = 0; i < cut.size(); ++i) {
            if (cut[i]) moved.push_back(2.0 * pile.particles.radius[i]);
            keep[i] = !cut[i];
        }
        placed = bed{};
        placed.width = width;
        placed.particles = detail::kept(pile.particles, keep);
        placed.particles.reserve(pile.particles.size() + 1);
        report.moved_discs = moved.size();
        // Above the intruder too: in a shallow bed it can stand out of the pile.
        detail::deposit_lattice(placed.particles, moved, ph, width,
                                std::max(detail::highest_top(pile.particles), y_c + R), spacing,
                                spec.deposit_speed, rng);
        placed.intruder =
            placed.particles.add(Eigen::Vector2d(x_c, y_c), R, ph.intruder_density, intruder_material, ph.body);
        relax(placed);
        // Aim within half the tolerance (leaving the other half to the rest check), except at
        // the last attempt.
        const bool last = attempt == spec.max_placement_attempts;
        const double aim = last ? 1.0 : 0.5;
        const double tolerance = spec.depth_tolerance * d;
        double error = measure(placed, column).depth - target;
        report.depth_errors.push_back(error);
        // In a shallow bed the relaxed depth scatters by ~1 d between attempts (the intruder sinks
        // 1-3 d through the frictionless bed), and the rest check moves it by < 0.01 d: a last
        // attempt outside the tolerance falls back on the closest earlier one inside it (which
        // missed only the aim).
        if (!last && std::abs(error) > aim * tolerance && std::abs(error) <= tolerance &&
            (!fallback || std::abs(error) < std::abs(fallback_error)))
            fallback = placed, fallback_error = error, fallback_moved = report.moved_discs;
        if (last && std::abs(error) > tolerance && fallback) {
            placed = std::move(*fallback);
            error = fallback_error;
            report.moved_discs = fallback_moved;
        }
        if (std::abs(error) <= aim * tolerance) {
            detail::settle_in<Simulation>(placed, ph, 0.0, spec.threads, report,
                                          [&](auto& sim) { return detail::rest_check(sim, spec, observe); });
            if (std::abs(measure(placed, column).depth - target) <= spec.depth_tolerance * d) break;
        }
        if (last) {
            std::string errors;
            for (double e : report.depth_errors) errors += (errors.empty() ? "" : ", ") + format_rounded(e / d);
            throw simulation_failure("bed preparation: intruder depth " +
                                     format_rounded(measure(placed, column).depth / d) + " d misses the target " +
                                     format_rounded(spec.depth) + " +- " + format_rounded(spec.depth_tolerance) +
                                     " d after " + format_rounded(attempt) + " attempts (relaxed depth errors " + errors +
                                     " d; in a shallow bed they scatter by ~1 d: another seed or a deeper target may fit)");
        }
        offset += measure(placed, column).depth - target;
    }
    report.metrics = measure(placed, column);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return {std::move(placed), report};
}

/// Settles `b` again after its bodies changed (a resized intruder, scaled or disc masses), as
/// prepare_bed ends: the quenched relaxation (relax_dt, settle_damping_time, relax_energy,
/// relax_quiet_time; without friction unless spec.paper_law_throughout), first with the intruder
/// held, then free, and the rest check at the paper's parameters (check_dt, check_time,
/// rest_energy; max_stage_time, threads). Without friction by default: the paper's viscous
/// tangential force holds nothing at zero sliding speed, so friction slows the relaxation but
/// does not change what rest is. Holding the intruder first lets the discs close the gaps around
/// it while it stays where it was; released unbalanced, it would ring for seconds at the paper's
/// restitution.
/// Returns the stages' steps and simulated time and the settled bed's metrics.
template <class Simulation>
preparation_report resettle(const constants& ph, bed& b, const bed_spec& spec, const settle_observer& observe = {}) {
    const auto wall_start = std::chrono::steady_clock::now();
    ph.validate();
    spec.validate();
    if (!b.has_intruder()) throw invalid_parameter("bed", "has no intruder");
    preparation_report report;
    const constants relaxing = detail::relaxation_law(ph, spec);
    const double inverse_mass = b.particles.inverse_mass[b.intruder];
    b.particles.inverse_mass[b.intruder] = 0.0;
    b.particles.velocity[b.intruder].setZero();
    detail::settle_in<Simulation>(b, relaxing, spec.settle_damping_time, spec.threads, report,
                                  [&](auto& sim) { return detail::relax(sim, spec, "relax, intruder held", observe); });
    b.particles.inverse_mass[b.intruder] = inverse_mass;
    detail::settle_in<Simulation>(b, relaxing, spec.settle_damping_time, spec.threads, report,
                                  [&](auto& sim) { return detail::relax(sim, spec, "relax", observe); });
    detail::settle_in<Simulation>(b, ph, 0.0, spec.threads, report,
                                  [&](auto& sim) { return detail::rest_check(sim, spec, observe); });
    report.placement_attempts = 1;
    report.metrics = measure(b, spec.surface_column * ph.mean_diameter);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return report;
}

/// Every body of `b` becomes a disc of thickness `thickness` of its own density: m = rho pi r^2 t,
/// I = m r^2 / 2, where rho = m / (4/3 pi r^3) is read from the sphere bodies `b` must have (a bed
/// file's convention). With t = 4 r0 / 3 a body of radius r0 keeps its mass. The bed is then no
/// longer at rest: resettle it.
inline void use_disc_bodies(bed& b, double thickness) {
    require_positive("disc thickness", thickness);
    const body_model sphere{body::sphere}, disc{body::disc, thickness};
    auto& p = b.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double density = p.mass[i] / sphere.mass(p.radius[i], 1.0);
        const bool held = p.inverse_mass[i] == 0.0;
        p.mass[i] = disc.mass(p.radius[i], density);
        p.inverse_mass[i] = held ? 0.0 : 1.0 / p.mass[i];
        if (p.inverse_inertia[i] != 0.0) p.inverse_inertia[i] = 1.0 / disc.inertia(p.mass[i], p.radius[i]);
    }
}

/// The moments of inertia of disc bodies, I = m r^2 / 2, for a bed of disc masses read from a file
/// (which stores masses, and whose convention gives I = 2/5 m r^2); held rotations stay held.
inline void use_disc_inertias(bed& b) {
    const body_model disc{body::disc};
    auto& p = b.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.inverse_inertia[i] != 0.0) p.inverse_inertia[i] = 1.0 / disc.inertia(p.mass[i], p.radius[i]);
}

/// The paper's D -> D' test in one settled bed: the intruder of `b` gets `radius` at the same
/// centre and the same mass (its moment of inertia the body model's at the new radius), the bed
/// discs the new disc overlaps (more deeply than the intruder's contacts at rest) are removed, and
/// the bed settles as prepare_bed's does: the frictionless, quenched relaxation (relax_dt,
/// settle_damping_time, relax_energy, relax_quiet_time), first with the intruder held, then
/// free, and the rest check at the paper's parameters (check_dt, check_time, rest_energy;
/// max_stage_time, threads). Everything else is the bed's own, so a run in it differs from one in
/// `b` only by the intruder's size (and the discs removed; report.moved_discs counts them).
template <class Simulation>
std::pair<bed, preparation_report> resize_intruder(const constants& ph, bed b, double radius, const bed_spec& spec,
                                                   const settle_observer& observe = {}) {
    const auto wall_start = std::chrono::steady_clock::now();
    ph.validate();
    spec.validate();
    require_positive("intruder radius", radius);
    if (!b.has_intruder()) throw invalid_parameter("bed", "has no intruder");
    const std::size_t k = b.intruder;
    const Eigen::Vector2d centre = b.particles.position[k];
    if (centre.x() - radius < 0.0 || centre.x() + radius > b.width || centre.y() - radius < 0.0)
        throw invalid_parameter("intruder radius", format_rounded(radius) + " m: the intruder would cross a wall or the floor");
    // A disc goes when the new disc would overlap it by more than the deepest contact the intruder
    // has at rest (Hertz overlaps; so the same radius removes nothing).
    double rest_overlap = 0.0;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        if (i != k)
            rest_overlap = std::max(rest_overlap, b.particles.radius[k] + b.particles.radius[i] -
                                                      (b.particles.position[i] - centre).norm());
    std::vector<char> keep(b.particles.size(), 1);
    std::size_t removed = 0, removed_before = 0;
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        if (i == k || radius + b.particles.radius[i] - (b.particles.position[i] - centre).norm() <= rest_overlap) continue;
        keep[i] = 0;
        ++removed;
        removed_before += i < k;
    }
    b.particles.radius[k] = radius;
    b.particles.inverse_inertia[k] = 1.0 / ph.body.inertia(b.particles.mass[k], radius);
    b.particles = detail::kept(b.particles, keep);
    b.intruder = k - removed_before;

    preparation_report report = resettle<Simulation>(ph, b, spec, observe);
    report.moved_discs = removed;
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    return {std::move(b), report};
}

}  // namespace talus::intruder
