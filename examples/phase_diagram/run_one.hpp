#pragma once
// One run of the sweep: the bed perturbed for its seed, driven at (A, f), written to runs/<run>/.
#include "../common/analysis_json.hpp"
#include "../common/interrupt.hpp"
#include "../common/progress.hpp"
#include "bodies.hpp"
#include "settings.hpp"
#include "simulations.hpp"
#include "sweep_plan.hpp"

#include <talus/io/atomic_file.hpp>
#include <talus/io/csv.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace phase_diagram {

/// Progress of a run in flight: a line every --progress-every wall seconds with the simulated
/// time, the rate and an ETA (long full-scale runs take hours).
struct run_progress {
    const settings& s;
    const run_point& pt;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    talus_programs::step_rate rate{};
    bool started = false;
    template <class Simulation>
    void sample(const intruder::intruder_sample&, const Simulation&) {}
    void progress(double t, std::uint64_t step, std::uint64_t steps) {
        rate.update(step);
        if (!started) {
            started = true;
            if (step > 0 && !s.quiet)
                std::fprintf(stderr, "phase_diagram: %s continues from its checkpoint at t = %.6g s\n", pt.id.c_str(),
                             t);
        }
        const auto now = std::chrono::steady_clock::now();
        if (s.quiet || std::chrono::duration<double>(now - last).count() < s.progress_every) return;
        last = now;
        std::fprintf(stderr, "phase_diagram: %s  t = %.4f s  %.1f %%  %.0f steps/s  ETA %s\n", pt.id.c_str(), t,
                     100.0 * static_cast<double>(step) / static_cast<double>(std::max<std::uint64_t>(steps, 1)),
                     rate.per_second(), talus_programs::clock_text(rate.eta_seconds(steps)).c_str());
    }
};

/// The drive of run `pt` at the settings' law and integrator, from its checkpoint when it has one.
inline intruder::run_result drive_run(const settings& s, const run_point& pt, const intruder::bed& b,
                                      const intruder::run_settings& spec, const fs::path& dir, const std::string& key) {
    intruder::run_checkpoint checkpoint;
    if (s.checkpoint_every > 0.0)
        checkpoint = {dir / "run.checkpoint", s.checkpoint_every, key,
                      [] { return talus_programs::pending_signal() != 0; }};
    return s.contact == "lammps-granular"
               ? intruder::run_experiment<lammps_law_simulation_type>(s.physics, b, spec, run_progress{s, pt},
                                                                      s.bed.surface_column, checkpoint)
           : s.integrator == "verlet-implicit"
               ? intruder::run_experiment<implicit_simulation_type>(s.physics, b, spec, run_progress{s, pt},
                                                                    s.bed.surface_column, checkpoint)
               : intruder::run_experiment<simulation_type>(s.physics, b, spec, run_progress{s, pt},
                                                           s.bed.surface_column, checkpoint);
}

inline void write_trajectory(const fs::path& file, const intruder::run_result& r) {
    std::vector<std::vector<double>> rows;
    rows.reserve(r.samples.size());
    for (const auto& x : r.samples) {
        const auto values = intruder::sample_values(x);
        rows.emplace_back(values.begin(), values.end());
    }
    talus::io::write_csv(file, intruder::sample_columns(), rows);
}

/// The run's analysis and cost into its summary; `initial_depth` is the bed's before the run.
inline void add_result(nlohmann::json& j, const settings& s, const intruder::run_result& r, double initial_depth) {
    talus_programs::add_analysis(j, r.analysis);
    j["final_depth"] = initial_depth - r.analysis.final_rise;
    j["steps"] = r.steps;
    j["wall_time"] = r.wall_seconds;
    j["particle_steps_per_s"] = r.particle_steps_per_second;
    if (s.integrator == "verlet-implicit") {
        j["friction_sweeps_mean"] = r.friction_sweeps_mean;
        j["friction_sweeps_most"] = r.friction_sweeps_most;
        j["friction_unconverged_steps"] = r.friction_unconverged_steps;
    }
}

/// A run that made no steps: its status and why.
inline void mark_not_run(nlohmann::json& j, const char* status, const char* note) {
    j["status"] = status;
    j["note"] = note;
    j["steps"] = 0;
    j["wall_time"] = 0.0;
}

/// One run: perturb, drive, write trajectory.csv then summary.json (the completion mark), atomically.
inline nlohmann::json do_run(const settings& s, const run_point& pt, const intruder::bed& base, const std::string& key,
                             double column) {
    const fs::path dir = s.out / "runs" / pt.id;  // made by the caller, which holds its run.lock
    intruder::run_settings spec = s.drive;
    spec.amplitude = pt.amplitude;
    spec.frequency = pt.frequency;
    spec.dt = pt.dt;
    nlohmann::json j{{"key", key},
                     {"amplitude", pt.amplitude},
                     {"frequency", pt.frequency},
                     {"seed", pt.seed},
                     {"A_omega", a_omega(pt)},
                     {"dt", spec.dt},
                     {"duration", spec.duration},
                     {"run", pt.id},
                     {"integrator", s.integrator},
                     {"contact", s.contact}};
    if (s.drive.centred_strokes) j["centred_strokes"] = true;
    intruder::bed b = base;
    const auto metrics = intruder::measure(b, column);
    j["initial_depth"] = metrics.depth;
    j["particles"] = metrics.bed_particles;
    try {
        intruder::check_stroke(b, s.physics, spec);
    } catch (const talus::invalid_parameter& e) {
        mark_not_run(j, "stroke_too_wide", e.what());
        talus::io::write_file_atomically(dir / "summary.json", j.dump(1) + "\n");
        return j;
    }
    intruder::kick_bed_discs(b, static_cast<std::uint64_t>(pt.seed), s.kick);  // the ensemble member
    bodies_of_run(b, s);
    if (s.resettle || s.lock_rotation)
        j["bodies"] = {{"resettled", s.resettle},
                       {"disc_masses", s.disc_masses},
                       {"lock_rotation", s.lock_rotation},
                       {"intruder_mass", b.particles.mass[b.intruder]}};
    try {
        const auto r = drive_run(s, pt, b, spec, dir, key);
        write_trajectory(dir / "trajectory.csv", r);
        add_result(j, s, r, metrics.depth);
    } catch (const talus::simulation_failure& e) {
        mark_not_run(j, "failed", e.what());
    }
    talus::io::write_file_atomically(dir / "summary.json", j.dump(1) + "\n");
    return j;
}

}  // namespace phase_diagram
