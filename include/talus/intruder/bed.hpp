#pragma once
// Bed preparation: deposit polydisperse discs on a jittered lattice, settle them under gravity,
// cut a hole at the target depth below the free surface for the intruder, settle again, and
// check rest at the paper's parameters. The protocol and its reasons: docs/intruder.md.
// The parts: bed_spec.hpp (what to build), bed_metrics.hpp (what describes a bed), settle.hpp
// (the settling stages).

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/particles.hpp>
#include <talus/intruder/bed_metrics.hpp>
#include <talus/intruder/bed_spec.hpp>
#include <talus/intruder/random.hpp>
#include <talus/intruder/settle.hpp>
#include <talus/intruder/system.hpp>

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

/// Summary of a preparation.
struct preparation_report {
    bed_metrics metrics;
    double settle_time = 0.0;  ///< simulated time of all stages [s]
    std::uint64_t settle_steps = 0;
    int placement_attempts = 0;
    std::size_t moved_discs = 0;       ///< discs cut out for the intruder and poured back on top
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

/// One settling stage of `b` in an undriven `Simulation` with contact law `law` and damping time
/// `damping_time`: `stage(sim)` runs it and returns its steps; steps and simulated time go to `report`.
template <class Simulation, class Stage>
void settle_in(bed& b, const constants& law, double damping_time, int threads, preparation_report& report,
               Stage&& stage) {
    auto sim = make_simulation<undriven_t<Simulation>>(law, b.width, drive::none{}, damping_time);
    sim.particles() = std::move(b.particles);
    sim.set_threads(threads);
    report.settle_steps += stage(sim);
    report.settle_time += sim.time();
    b.particles = std::move(sim.particles());
}

}  // namespace detail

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
        const auto [y_c, cut] =
            detail::cut_hole(pile.particles, x_c, surface0 - target + offset, R, packing * width, d);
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
                                std::max(detail::highest_top(pile.particles), y_c + R), spacing, spec.deposit_speed,
                                rng);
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
            throw simulation_failure(
                "bed preparation: intruder depth " + format_rounded(measure(placed, column).depth / d) +
                " d misses the target " + format_rounded(spec.depth) + " +- " + format_rounded(spec.depth_tolerance) +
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

/// An ensemble member of a settled bed: for `seed` k >= 1 every bed disc (not the intruder) gets a
/// velocity uniform in a disc of radius `kick` [m/s], drawn in particle order from random_source(k)
/// (portable: the same bits on every platform); seed 0 or kick 0 leaves the bed as settled.
inline void kick_bed_discs(bed& b, std::uint64_t seed, double kick) {
    require_non_negative("kick", kick);
    if (seed == 0 || kick == 0.0) return;
    random_source random(seed);
    auto& p = b.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto dv = random.in_disc<space2::vector>(kick);
        if (i != b.intruder) p.velocity[i] += dv;
    }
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
        throw invalid_parameter("intruder radius",
                                format_rounded(radius) + " m: the intruder would cross a wall or the floor");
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
        if (i == k || radius + b.particles.radius[i] - (b.particles.position[i] - centre).norm() <= rest_overlap)
            continue;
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
