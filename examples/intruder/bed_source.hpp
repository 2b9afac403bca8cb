#pragma once
// The run's bed: loaded from --bed, reused from OUT/bed.data when its parameters match, or
// prepared (and cached there).

#include "program.hpp"
#include "settings.hpp"

#include "../common/interrupt.hpp"  // a preparation stops on SIGINT, SIGTERM, SIGHUP
#include "../common/progress.hpp"

#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace intruder_app {

/// A fingerprint of everything that determines a prepared bed (a cached bed is reused only if it matches).
inline std::string bed_key(const intruder::constants& ph, const intruder::bed_spec& b) {
    std::ostringstream o;
    auto put = [&](double v) { o << talus::io::format_number(v) << ' '; };
    o << "v2 " << b.particles << ' ' << b.seed << ' ' << b.max_placement_attempts << ' ';
    for (double v :
         {b.width, b.depth, b.depth_tolerance, b.intruder_x, b.lattice_spacing, b.deposit_speed, b.settle_damping_time,
          b.pour_tangential_damping, b.pour_dt, b.pour_energy, b.relax_dt, b.relax_energy, b.relax_quiet_time,
          b.rest_energy, b.check_dt, b.check_time, b.max_stage_time, b.check_every, b.surface_column})
        put(v);
    for (double v : {ph.mean_diameter, ph.diameter_spread, ph.bed_density, ph.intruder_diameter, ph.intruder_density,
                     ph.young_modulus, ph.poisson_ratio, ph.damping_time, ph.tangential_damping, ph.friction_bed,
                     ph.friction_intruder, ph.friction_wall, ph.tangential_stiffness, ph.gravity})
        put(v);
    if (ph.intruder_young_modulus) put(*ph.intruder_young_modulus);  // absent from the earlier beds' keys
    return talus::hex16(talus::fnv1a64(o.str()));
}

inline std::string bed_title(const std::string& key, const intruder::bed_spec& b) {
    return "talus intruder bed key=" + key + " particles=" + std::to_string(b.particles) +
           " width_d=" + talus::io::format_number(b.width) + " depth_d=" + talus::io::format_number(b.depth) +
           " seed=" + std::to_string(b.seed);
}

/// The first line of a data file, or "" when it cannot be read.
inline std::string first_line(const fs::path& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    return line;
}

struct bed_origin {
    std::string source;  ///< prepared, cached, loaded
    fs::path file;
    std::optional<intruder::preparation_report> preparation;
};

struct obtained_bed {
    intruder::bed bed;
    bed_origin origin;
};

/// --bed's bed, copied into OUT/bed.data to stay with the results (title, hence key, unchanged);
/// `bed_copy` names a copy this run made, for a refusal to take back.
inline obtained_bed load_input_bed(const settings& s, std::optional<fs::path>& bed_copy) {
    obtained_bed got;
    try {
        got.bed = intruder::load_bed(*s.bed_file);
    } catch (const talus::invalid_parameter& e) {
        throw usage_error("--bed", e.what());
    }
    got.origin = {"loaded", *s.bed_file, std::nullopt};
    const fs::path cached = s.out / "bed.data";
    std::error_code ec;
    if (!fs::equivalent(*s.bed_file, cached, ec)) {
        if (!fs::exists(cached, ec)) bed_copy = cached;
        intruder::save_bed(cached, got.bed, first_line(*s.bed_file));
    }
    return got;
}

/// Refuses a bed or a stroke that cannot work before time is spent on the bed.
template <class Profile>
void check_planned_bed(const settings& s) {
    intruder::check_bed_spec(s.physics, s.bed);
    if (s.drive.duration == 0.0) return;
    intruder::bed planned;
    planned.width = s.bed.width * s.physics.mean_diameter;
    const double x0 = (s.bed.intruder_x < 0.0 ? 0.5 * s.bed.width : s.bed.intruder_x) * s.physics.mean_diameter;
    planned.intruder = planned.particles.add(Eigen::Vector2d(x0, 0.0), s.physics.intruder_radius(),
                                             s.physics.intruder_density, intruder::intruder_material, s.physics.body);
    intruder::check_stroke<Profile>(planned, s.physics, s.drive);
}

/// A new bed, saved as OUT/bed.data under `key`.
template <intruder::intruder_system Simulation>
obtained_bed prepare_new_bed(const settings& s, const std::string& key, talus_programs::progress_line& progress) {
    check_planned_bed<intruder::motion_profile_t<Simulation>>(s);
    progress.note(said("preparing a bed of ") + std::to_string(s.bed.particles) + " discs, width " +
                  talus::io::format_number(s.bed.width) + " d, intruder at depth " +
                  talus::io::format_number(s.bed.depth) + " d (seed " + std::to_string(s.bed.seed) + ")");
    const auto start = std::chrono::steady_clock::now();
    auto observe = [&](const intruder::settle_progress& p) {
        talus_programs::throw_if_interrupted("while preparing the bed");
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        progress.show(talus_programs::settle_text(program_name(), p.stage, p.time, p.kinetic_energy_per_particle,
                                                  p.target, wall));
    };
    auto [prepared, report] = intruder::prepare_bed<Simulation>(s.physics, s.bed, observe);
    const fs::path cached = s.out / "bed.data";
    talus::io::remove_stale_temporaries(cached);
    intruder::save_bed(cached, prepared, bed_title(key, s.bed));
    char line[200];
    std::snprintf(line, sizeof line, "%s: bed ready in %s: height %.2f d, intruder depth %.2f d",
                  program_name().c_str(), talus_programs::clock_text(report.wall_seconds).c_str(),
                  report.metrics.bed_height / s.physics.mean_diameter, report.metrics.depth / s.physics.mean_diameter);
    progress.note(line);
    return {std::move(prepared), {"prepared", cached, report}};
}

/// The bed of the run (also saved to --save-bed).
template <intruder::intruder_system Simulation>
obtained_bed obtain_bed(const settings& s, talus_programs::progress_line& progress, std::optional<fs::path>& bed_copy) {
    const std::string key = bed_key(s.physics, s.bed);
    const fs::path cached = s.out / "bed.data";
    obtained_bed got;
    if (s.bed_file) {
        got = load_input_bed(s, bed_copy);
    } else if (first_line(cached).find("key=" + key + " ") != std::string::npos) {
        got = {intruder::load_bed(cached), {"cached", cached, std::nullopt}};
        progress.note(said("reusing the bed in ") + cached.string() + " (same parameters; delete it to prepare anew)");
    } else {
        got = prepare_new_bed<Simulation>(s, key, progress);
    }
    if (s.save_bed) intruder::save_bed(*s.save_bed, got.bed, bed_title(key, s.bed));
    return got;
}

}  // namespace intruder_app
