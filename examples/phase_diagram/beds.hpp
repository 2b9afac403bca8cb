#pragma once
// The beds the runs start from: prepared, resized or resettled once by rank 0, reused while their title matches.
#include "../common/progress.hpp"
#include "bodies.hpp"
#include "file_texts.hpp"
#include "settings.hpp"
#include "simulations.hpp"

#include <talus/io/number_format.hpp>

#include <chrono>
#include <cstdint>
#include <iostream>
#include <sstream>
#include <string>

namespace phase_diagram {

using talus::io::format_number;

/// The bed file of ensemble member `seed` (prepared by rank 0 when missing or stale).
inline fs::path bed_path(const settings& s, int seed) {
    if (s.bed_file)
        return s.resize_diameter ? s.out / "bed-resized.data" : s.resettle ? s.out / "bed-resettled.data" : *s.bed_file;
    const std::uint64_t bed_seed = s.bed.seed + (s.ensemble == "beds" ? static_cast<std::uint64_t>(seed) : 0u);
    return s.out / ("bed-seed" + std::to_string(bed_seed) + ".data");
}

/// A prepared bed's first line: everything it was prepared from, so that other flags prepare another.
inline std::string bed_title(const settings& s, std::uint64_t seed) {
    std::ostringstream o;
    o << "talus phase_diagram bed particles=" << s.bed.particles << " width_d=" << format_number(s.bed.width)
      << " depth_d=" << format_number(s.bed.depth) << " intruder_x_d=" << format_number(s.bed.intruder_x)
      << " D=" << format_number(s.physics.intruder_diameter) << " E=" << format_number(s.physics.young_modulus)
      << " a=" << format_number(s.physics.damping_time) << " seed=" << seed;
    if (s.bed.paper_law_throughout) o << " relaxation=paper";
    if (s.bed.friction_settle_time > 0.0) o << " settle_time=" << format_number(s.bed.friction_settle_time);
    return o.str();
}

/// A progress line every --progress-every wall seconds while a bed settles (a stiff bed can take an hour).
inline intruder::settle_observer settle_progress_lines(const settings& s, bool quiet) {
    if (quiet) return {};
    const auto start = std::chrono::steady_clock::now();
    return [&s, start, last = start](const intruder::settle_progress& p) mutable {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last).count() < s.progress_every) return;
        last = now;
        std::cerr << talus_programs::settle_text("phase_diagram", p.stage, p.time, p.kinetic_energy_per_particle,
                                                 p.target, std::chrono::duration<double>(now - start).count())
                  << '\n';
    };
}

/// How far the intruder moved while its bed settled, in mean diameters.
inline double intruder_moved_d(const intruder::bed& b, const Eigen::Vector2d& before, const settings& s) {
    return (b.particles.position[b.intruder] - before).norm() / s.physics.mean_diameter;
}

/// DIR/bed-resized.data: the --bed with its intruder at --resize-intruder (made when missing or
/// made from another bed or diameter).
inline void resize_bed(const settings& s, bool quiet) {
    const fs::path path = bed_path(s, 0);
    const std::string title = "talus phase_diagram resized bed source=" + fingerprint(file_text(*s.bed_file)) +
                              " D=" + format_number(*s.resize_diameter);
    if (first_line(path) == title) return;
    intruder::bed source = load_given_bed(*s.bed_file);
    if (!quiet)
        std::cerr << "phase_diagram: resizing the intruder of " << s.bed_file->string()
                  << " to D = " << format_number(*s.resize_diameter) << " m -> " << path.string() << "\n";
    const Eigen::Vector2d before = source.particles.position[source.intruder];
    auto [b, report] = intruder::resize_intruder<simulation_type>(s.physics, source, 0.5 * *s.resize_diameter, s.bed,
                                                                  settle_progress_lines(s, quiet));
    if (!quiet)
        std::cerr << "phase_diagram: resized in " << format_number(report.wall_seconds) << " s: " << report.moved_discs
                  << " discs removed, the intruder moved " << format_number(intruder_moved_d(b, before, s))
                  << " d while settling, depth " << format_number(report.metrics.depth / s.physics.mean_diameter)
                  << " d\n";
    intruder::save_bed(path, b, title);
}

/// DIR/bed-resettled.data: the --bed with the runs' bodies (--mass-factor, --disc-masses), settled
/// again (made when missing or made from another bed or other bodies).
inline void resettle_bed(const settings& s, bool quiet) {
    const fs::path path = bed_path(s, 0);
    const std::string title = "talus phase_diagram resettled bed source=" + fingerprint(file_text(*s.bed_file)) +
                              " mass_factor=" + format_number(s.mass_factor) +
                              " disc_masses=" + (s.disc_masses ? "1" : "0");
    if (first_line(path) == title) return;
    intruder::bed b = load_given_bed(*s.bed_file);
    if (!quiet)
        std::cerr << "phase_diagram: settling " << s.bed_file->string() << " again with the runs' bodies -> "
                  << path.string() << "\n";
    const Eigen::Vector2d before = b.particles.position[b.intruder];
    change_masses(b, s);
    const auto report = intruder::resettle<simulation_type>(s.physics, b, s.bed, settle_progress_lines(s, quiet));
    if (!quiet)
        std::cerr << "phase_diagram: settled in " << format_number(report.wall_seconds) << " s: the intruder moved "
                  << format_number(intruder_moved_d(b, before, s)) << " d, depth "
                  << format_number(report.metrics.depth / s.physics.mean_diameter) << " d\n";
    intruder::save_bed(path, b, title);
}

/// DIR/bed-seed<N>.data: a bed prepared from the flags (made when missing or made from other flags).
inline void prepare_bed(const settings& s, int member, bool quiet) {
    intruder::bed_spec spec = s.bed;
    spec.seed = s.bed.seed + static_cast<std::uint64_t>(member);
    const fs::path path = bed_path(s, member);
    const std::string title = bed_title(s, spec.seed);
    if (first_line(path) == title) return;
    if (!quiet) std::cerr << "phase_diagram: preparing " << path.string() << " (" << spec.particles << " discs)\n";
    auto [b, report] =
        s.bed.paper_law_throughout  // Gear is unstable at the paper's gamma_t and the pour's step
            ? intruder::prepare_bed<implicit_simulation_type>(s.physics, spec, settle_progress_lines(s, quiet))
            : intruder::prepare_bed<simulation_type>(s.physics, spec, settle_progress_lines(s, quiet));
    if (!quiet)
        std::cerr << "phase_diagram: bed ready in " << format_number(report.wall_seconds) << " s: height "
                  << format_number(report.metrics.bed_height / s.physics.mean_diameter) << " d, depth "
                  << format_number(report.metrics.depth / s.physics.mean_diameter) << " d, packing "
                  << format_number(report.metrics.packing_fraction) << ", E/particle "
                  << format_number(report.metrics.kinetic_energy_per_particle) << " J\n";
    intruder::save_bed(path, b, title);
}

inline void prepare_beds(const settings& s, bool quiet) {
    if (s.bed_file) {
        if (s.resize_diameter) resize_bed(s, quiet);
        if (s.resettle) resettle_bed(s, quiet);
        return;
    }
    for (int k = 0; k < bed_count(s); ++k) prepare_bed(s, k, quiet);
}

}  // namespace phase_diagram
