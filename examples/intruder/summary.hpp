#pragma once
// summary.json: the run's parameters, its bed, and the rise analysis; and the closing line that
// names it.

#include "bed_source.hpp"  // bed_origin
#include "motion_flags.hpp"
#include "program.hpp"
#include "settings.hpp"

#include "../common/analysis_json.hpp"
#include "../common/openmp_waits.hpp"

#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <string>

namespace intruder_app {

/// `intruder_mass`: the bed's own (a --bed's intruder may be heavier than the constants' density gives).
inline nlohmann::json physics_json(const intruder::constants& ph, double intruder_mass) {
    return {
        {"mean_diameter", ph.mean_diameter},
        {"diameter_range", {ph.mean_diameter * (1 - ph.diameter_spread), ph.mean_diameter * (1 + ph.diameter_spread)}},
        {"bed_density", ph.bed_density},
        {"intruder_diameter", ph.intruder_diameter},
        {"intruder_density", ph.intruder_density},
        {"intruder_mass", intruder_mass},
        {"bed_disc_mass_mean_diameter", ph.body.mass(0.5 * ph.mean_diameter, ph.bed_density)},
        {"young_modulus", ph.young_modulus},
        {"intruder_young_modulus", ph.intruder_modulus()},
        {"poisson_ratio", ph.poisson_ratio},
        {"damping_time", ph.damping_time},
        {"tangential_damping", ph.tangential_damping},
        {"friction_bed", ph.friction_bed},
        {"friction_intruder", ph.friction_intruder},
        {"friction_wall", ph.friction_wall},
        {"gravity", ph.gravity},
        {"intruder_inertia", "2/5 M R^2 (sphere), rotation free"}};
}

inline nlohmann::json bed_json(const intruder::bed_metrics& m, const intruder::constants& ph,
                               const bed_origin& origin) {
    const double d = ph.mean_diameter;
    nlohmann::json j{{"source", origin.source},
                     {"file", origin.file.string()},
                     {"particles", m.bed_particles},
                     {"width", m.width},
                     {"width_d", m.width / d},
                     {"free_surface", m.free_surface},
                     {"bed_height", m.bed_height},
                     {"bed_height_d", m.bed_height / d},
                     {"depth", m.depth},
                     {"depth_d", m.depth / d},
                     {"intruder_x", m.intruder_x},
                     {"intruder_y", m.intruder_y},
                     {"kinetic_energy_per_particle", m.kinetic_energy_per_particle},
                     {"packing_fraction", m.packing_fraction}};
    if (origin.preparation) {
        const auto& r = *origin.preparation;
        j["preparation"] = {{"wall_time", r.wall_seconds},  {"simulated_time", r.settle_time},
                            {"steps", r.settle_steps},      {"placement_attempts", r.placement_attempts},
                            {"moved_discs", r.moved_discs}, {"depth_errors", r.depth_errors}};
    }
    return j;
}

/// What every summary holds: the program, its parameters and its bed.
template <class Profile>
nlohmann::json summary_json(const settings& s, const std::string& model_name, const intruder::bed& b,
                            const intruder::bed_metrics& metrics, const bed_origin& origin) {
    const double d = s.physics.mean_diameter;
    nlohmann::json summary{{"program", program_name()},
                           {"preset", s.preset},
                           {"model", model_name},
                           {"parameters",
                            {{"duration", s.drive.duration},
                             {"dt", s.drive.dt},
                             {"integrator", s.integrator},
                             {"sample_every", s.drive.sample_every},
                             {"particles", metrics.bed_particles},
                             {"width_d", metrics.width / d},
                             {"depth_target_d", s.bed_file ? nlohmann::json(nullptr) : nlohmann::json(s.bed.depth)},
                             {"seed", s.bed_file ? nlohmann::json(nullptr) : nlohmann::json(s.bed.seed)},
                             {"kick_seed", s.kick_seed},
                             {"kick", s.kick},
                             {"threads", s.drive.threads},
                             {"omp_waits", talus_programs::omp_waits()},
                             {"physics", physics_json(s.physics, b.has_intruder() ? b.particles.mass[b.intruder]
                                                                                  : s.physics.intruder_mass())}}},
                           {"bed", bed_json(metrics, s.physics, origin)},
                           {"bed_height", metrics.bed_height},
                           {"free_surface", metrics.free_surface},
                           {"depth", metrics.depth}};
    summary["parameters"].update(motion_flags<Profile>::json(s.drive));
    if (s.save_bed) summary["saved_bed"] = s.save_bed->string();
    return summary;
}

/// The run's analysis and speed.
inline void add_run(nlohmann::json& summary, const intruder::run_result& result) {
    talus_programs::add_analysis(summary, result.analysis);
    summary["initial_window"] = result.analysis.initial_window;
    summary["steps"] = result.steps;
    summary["run_wall_time"] = result.wall_seconds;
    summary["steps_per_s"] = result.steps_per_second;
    summary["particle_steps_per_s"] = result.particle_steps_per_second;
    summary["stroke"] = {result.stroke_lower, result.stroke_upper};
    summary["files"] = {{"trajectory", "trajectory.csv"}, {"bed", "bed.data"}};
}

/// OUT/summary.json, its wall time up to now.
inline void write_summary(const fs::path& out, nlohmann::json& summary, double wall_seconds) {
    summary["wall_time"] = wall_seconds;
    talus::io::write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
}

/// "wrote OUT/summary.json (status ..., initial rise rate ..., final rise ...)".
inline void say_written(const fs::path& out, const nlohmann::json& summary) {
    std::cerr << said("wrote ") << out.string() << "/summary.json";
    if (summary.contains("status") && summary["status"] != "bed_only")
        std::cerr << " (status " << summary["status"].get<std::string>() << ", initial rise rate "
                  << talus::io::format_number(summary["initial_rise_rate"].get<double>()) << " m/s, final rise "
                  << talus::io::format_number(summary["final_rise"].get<double>()) << " m)";
    std::cerr << "\n";
}

}  // namespace intruder_app
