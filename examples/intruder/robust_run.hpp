#pragma once
// The intruder run with checkpoints, resume, VTK and LAMMPS dump output, the time-step check and
// blow-up handling (docs/robustness.md, "The intruder program"): app.hpp calls run() in place of
// intruder::run_experiment; the flags are robust_flags.hpp, the outputs run_outputs.hpp.
//
// Every output is written at step counts fixed by the flags (samples, snapshots, VTK and dump
// frames, checkpoints), so an interrupted run resumed from a checkpoint writes the same bytes:
// streamed files (trajectory.csv, particles.dump) go to "<file>.partial" and are cut back to the
// length stored in the checkpoint; frames and snapshots after it are rewritten identically.

#include "robust_flags.hpp"
#include "run_outputs.hpp"

#include <talus/intruder.hpp>
#include <talus/run/observers.hpp>
#include <talus/run/runner.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace intruder_robust {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;

/// Runs the experiment like intruder::run_experiment, with the outputs above: talus::run::run_to
/// with the trajectory, the snapshots, the VTK series and the LAMMPS dump as observers, in that
/// order at a step. Returns the result; throws talus::simulation_failure after writing
/// OUT/last_good.checkpoint and OUT/last_good.vtp.
template <intruder::intruder_system Simulation>
intruder::run_result run(const intruder::constants& ph, const intruder::bed& b, const intruder::run_settings& spec,
                         const options& o, const fs::path& out, int snapshots, double surface_column,
                         const std::function<void(double, std::uint64_t, std::uint64_t)>& progress) {
    using profile = intruder::motion_profile_t<Simulation>;
    using motion = intruder::intruder_motion<profile>;
    ph.validate();
    spec.validate();
    intruder::check_stroke<profile>(b, ph, spec);
    const std::size_t k = b.intruder;
    const auto reach = motion::reach(spec);
    auto sim = intruder::make_driven_simulation<Simulation>(ph, b, spec);

    const std::uint64_t steps = spec.steps();
    const auto steps_of = [&](const std::optional<double>& every) -> std::uint64_t {
        const double seconds = every.value_or(0.0);
        return seconds > 0.0 ? std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(seconds / spec.dt)))
                             : 0;
    };
    const std::uint64_t checkpoint_every = o.checkpoint ? steps_of(o.checkpoint_every) : 0;
    const std::uint64_t vtk_every = steps_of(o.vtk_every), dump_every = steps_of(o.dump_every);
    const std::string print = fingerprint(motion::name, spec, b, o, snapshots);

    // Material slots -> LAMMPS types; the dump's box: the container up to twice the bed's top.
    double top = 0.0;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        top = std::max(top, b.particles.position[i].y() + b.particles.radius[i]);
    const std::array<double, 3> lower{0.0, 0.0, -0.5 * ph.mean_diameter},
        upper{b.width, 2.0 * top, 0.5 * ph.mean_diameter};

    intruder::run_result result;
    trajectory_recorder trajectory(result.samples, out / "trajectory.csv", k, b.particles.position[k].y(), b.width,
                                   surface_column * ph.mean_diameter, spec.sample_steps());
    snapshot_recorder snapshot(out, b, ph, reach, snapshot_steps(spec, snapshots));
    // Without --vtk-every or --dump-every (0 steps) these two write nothing; their records are empty.
    talus::run::vtk_series_observer vtk(out, vtk_every, "particles", talus::io::vtk_options{}, "intruder.vtk_times");
    talus::run::lammps_dump_observer dump(out / "particles.dump", dump_every, {1, 2, 3}, lower, upper, "intruder.dump");
    talus::run::last_good_vtp last_good(out / "last_good.vtp");

    talus::run::options plan;
    plan.progress = progress;
    plan.check_health_every_chunk = true;
    auto& c = plan.checkpoint;
    c.failure_file = out / "last_good.checkpoint";  // with the program's records: `--resume` of it continues the run
    c.fingerprint = print;
    c.prefix = "intruder";
    c.keep_wall_seconds = false;  // the final checkpoints of two runs compare byte for byte
    c.records.put("intruder.program", o.program);
    c.records.put("intruder.arguments", o.arguments);
    if (o.checkpoint) {
        c.file = *o.checkpoint;
        c.every = checkpoint_every;
        c.every_wall_seconds = checkpoint_every ? 0.0 : o.checkpoint_wall_seconds;
        c.at_end = !o.checkpoint_by_default;
        c.remove_at_end = o.checkpoint_by_default;  // the run is complete: nothing to resume
        c.stop_requested = [] { return talus_programs::pending_signal() != 0; };
    }

    if (o.resume) {
        // Every refusal of the file is one line naming it: `--resume: FILE: problem`.
        try {
            const talus::io::checkpoint_extra extra = talus::io::load_checkpoint(sim, *o.resume);
            if (extra.get_string("intruder.fingerprint") != print)
                throw talus::invalid_parameter(
                    o.resume->string(),
                    "checkpoint of another run (saved: " + extra.get_string("intruder.fingerprint") +
                        "; this run: " + print + "): give the flags and the bed of the interrupted run");
            // The streamed outputs continue in the interrupted run's --out.
            for (const char* name : {"trajectory.csv", "particles.dump"}) {
                if (std::string(name) == "particles.dump" && !dump_every) continue;
                const fs::path partial = (out / name).string() + ".partial";
                std::error_code ec;
                if (!fs::is_regular_file(partial, ec))
                    throw talus::invalid_parameter(o.resume->string(),
                                                   "the interrupted run's partial output '" + partial.string() +
                                                       "' is missing: give the --out of the interrupted run");
            }
            talus::run::load_observers(extra, trajectory, snapshot, vtk, dump);
        } catch (const talus::invalid_parameter& e) {
            throw resume_refusal(*o.resume, e);
        }
        plan.resumed = true;
    }

    talus::run::report report;
    try {
        report = talus::run::run_to(sim, steps, plan, trajectory, snapshot, vtk, dump, last_good);
    } catch (const talus::run::stopped& e) {
        throw talus_programs::interrupted(talus_programs::pending_signal(), o.checkpoint->string(),
                                          "at t = " + talus::format_rounded(e.time) + " s (step " +
                                              std::to_string(e.steps) + " of " + std::to_string(steps) + ")");
    } catch (const talus::simulation_failure& e) {
        if (!last_good.written()) throw;
        throw talus::simulation_failure(std::string(e.what()) + "; the last good state (step " +
                                        std::to_string(last_good.step()) +
                                        ", t = " + talus::io::format_number(last_good.time()) + " s) is in " +
                                        c.failure_file.string() + " and " + last_good.file().string());
    }

    result.steps = steps;
    result.wall_seconds = report.part_wall_seconds;
    result.steps_per_second = report.steps_per_second();
    result.particle_steps_per_second = result.steps_per_second * static_cast<double>(sim.particles().size());
    result.stroke_lower = b.particles.position[k].x() + reach.first;
    result.stroke_upper = b.particles.position[k].x() + reach.second;
    result.analysis = intruder::analyse_rise<profile>(result.samples, spec, b.particles.radius[k] + ph.mean_diameter,
                                                      spec.settled_rate * ph.mean_diameter);
    return result;
}

}  // namespace intruder_robust
