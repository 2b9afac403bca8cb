#pragma once
// The intruder run with checkpoints, resume, VTK and LAMMPS dump output, the time-step check and
// blow-up handling (docs/robustness.md, "The intruder program"). intruder_app.hpp hooks it in:
// add_options() in parse(), then run() in place of intruder::run_experiment.
//
// Every output is written at step counts fixed by the flags (samples, snapshots, VTK and dump
// frames, checkpoints), so an interrupted run resumed from a checkpoint writes the same bytes:
// streamed files (trajectory.csv, particles.dump) go to "<file>.partial" and are cut back to the
// length stored in the checkpoint; frames and snapshots after it are rewritten identically.

#include <talus/core/hash.hpp>
#include <talus/intruder.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>
#include <talus/io/vtk.hpp>
#include <talus/run/observers.hpp>
#include <talus/run/runner.hpp>
#include <talus/theory/time_step.hpp>

#include "../common/interrupt.hpp"        // checkpoint and stop on SIGINT, SIGTERM, SIGHUP
#include "../common/time_step_check.hpp"  // the time-step check, shared with phase_diagram

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace intruder_robust {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;

struct options {
    std::optional<fs::path> checkpoint, resume;
    std::optional<double> checkpoint_every;  ///< simulated seconds; none: every checkpoint_wall_seconds
    /// No --checkpoint: the program checkpoints to OUT/run.checkpoint anyway (removed when the run
    /// completes), so that a long run can always be resumed.
    bool checkpoint_by_default = false;
    double checkpoint_wall_seconds = 600.0;  ///< without --checkpoint-every
    std::string program;                     ///< stored in checkpoints: --resume FILE alone continues the run
    std::string arguments;                   ///< the run's flags, one per line, paths absolute
    std::optional<double> vtk_every;         ///< none: no VTK frames
    std::optional<double> dump_every;        ///< none: no LAMMPS dump
    bool force = false;                      ///< run a dt the time-step check refuses
};

/// Registers the flags on the program's CLI::App.
inline void add_options(CLI::App& app, options& o) {
    app.add_option_function<std::string>(
        "--checkpoint", [&o](const std::string& v) { o.checkpoint = fs::path(v); },
        "write the complete state to this file (atomically) every --checkpoint-every s and at the end "
        "(default OUT/run.checkpoint, every 10 wall minutes and on SIGINT/SIGTERM/SIGHUP, removed when the run completes)");
    app.add_option("--checkpoint-every", o.checkpoint_every,
                   "simulated time between checkpoints [s] (default: every 10 wall minutes)");
    app.add_option_function<std::string>(
        "--resume", [&o](const std::string& v) { o.resume = fs::path(v); },
        "continue an interrupted run from its checkpoint: the file carries the run's flags "
        "(only --threads, --quiet, --no-plots, --force may be given again, or a flag with its value unchanged)");
    app.add_option("--vtk-every", o.vtk_every,
                   "simulated time between ParaView frames (OUT/vtk/*.vtp, OUT/particles.pvd) [s] (default: none)");
    app.add_option("--dump-every", o.dump_every,
                   "simulated time between LAMMPS dump frames (OUT/particles.dump) [s] (default: none)");
    app.add_flag("--force", o.force, "run a --dt the time-step check refuses");
}

/// Checks the flags; throws talus::invalid_parameter naming the flag (the program exits 2).
inline void validate(const options& o, double dt) {
    const auto interval = [&](const char* flag, const std::optional<double>& v) {
        if (!v) return;
        talus::require_positive(flag, *v);
        if (*v < dt * (1.0 - 1e-9)) throw talus::invalid_parameter(flag, "must not be shorter than --dt");
    };
    interval("--checkpoint-every", o.checkpoint_every);
    interval("--vtk-every", o.vtk_every);
    interval("--dump-every", o.dump_every);
    if (o.resume) {
        std::error_code ec;
        if (!fs::is_regular_file(*o.resume, ec) || !std::ifstream(*o.resume))
            throw talus::invalid_parameter("--resume", "cannot read '" + o.resume->string() + "'");
    }
}

/// Checks the checkpoint's folder; after the output directory exists (the default checkpoint,
/// or --checkpoint OUT/FILE, goes there).
inline void validate_paths(const options& o) {
    if (o.checkpoint) {
        const fs::path parent = o.checkpoint->has_parent_path() ? o.checkpoint->parent_path() : fs::path(".");
        std::error_code ec;
        if (!fs::is_directory(parent, ec))
            throw talus::invalid_parameter("--checkpoint", "directory '" + parent.string() + "' does not exist");
        if (fs::is_directory(*o.checkpoint, ec))
            throw talus::invalid_parameter("--checkpoint", "'" + o.checkpoint->string() + "' is a directory");
        if (::access(parent.c_str(), W_OK) != 0)
            throw talus::invalid_parameter("--checkpoint", "directory '" + parent.string() + "' is not writable");
    }
}

/// A refusal of the --resume file as one line, `--resume: FILE: problem` (the file named once).
inline talus::invalid_parameter resume_refusal(const fs::path& file, const talus::invalid_parameter& e) {
    const std::string name = file.string(), message = e.what();
    return talus::invalid_parameter("--resume", message.rfind(name + ": ", 0) == 0 ? message : name + ": " + message);
}

/// The time-step check against the bed (examples/common/time_step_check.hpp): refuses (exit 2) a
/// dt not shorter than the shortest contact, and one with fewer than 50 steps per contact unless
/// --force; warns about the integrator's damping stability limit. Returns the warning lines.
template <class Simulation>
std::vector<std::string> check_time_step(const intruder::constants& ph, const intruder::bed& b,
                                         const intruder::run_settings& spec, bool force) {
    return talus_programs::check_time_step<Simulation>(
        ph, b, spec.dt, intruder::intruder_motion<intruder::motion_profile_t<Simulation>>::peak_speed(spec), force);
}

/// FNV-1a of the bed's position and radius bytes: a resume against another bed is refused even
/// when its size, width and intruder index agree.
inline std::uint64_t bed_checksum(const intruder::bed& b) {
    const auto& p = b.particles;
    std::string bytes(reinterpret_cast<const char*>(p.position.data()), p.position.size() * sizeof(p.position[0]));
    bytes.append(reinterpret_cast<const char*>(p.radius.data()), p.radius.size() * sizeof(double));
    return talus::fnv1a64(bytes);
}

/// What identifies a run's outputs: a checkpoint is resumed only by the same run (of the same motion).
inline std::string fingerprint(const char* motion, const intruder::run_settings& spec, const intruder::bed& b,
                               const options& o, int snapshots) {
    char bed[24];
    std::snprintf(bed, sizeof bed, " bed=%016llx", static_cast<unsigned long long>(bed_checksum(b)));
    std::string f = std::string("v3 ") + motion + bed;
    for (double v :
         {spec.amplitude, spec.frequency, spec.speed, spec.ramp_time, spec.duration, spec.dt, spec.sample_every,
          b.width, o.vtk_every.value_or(0.0), o.dump_every.value_or(0.0), static_cast<double>(b.intruder),
          static_cast<double>(b.particles.size()), static_cast<double>(snapshots)}) {
        f += ' ';
        f += talus::io::format_number(v);
    }
    return f;
}

/// Steps of the bed snapshots for the pictures: `count`, evenly spaced over the run, on samples.
inline std::vector<std::uint64_t> snapshot_steps(const intruder::run_settings& drive, int count) {
    std::vector<std::uint64_t> out;
    const std::uint64_t steps = drive.steps(), every = drive.sample_steps();
    for (int k = 0; k < count; ++k) {
        const double fraction = count == 1 ? 0.0 : static_cast<double>(k) / (count - 1);
        std::uint64_t step = static_cast<std::uint64_t>(
                                 std::llround(fraction * static_cast<double>(steps) / static_cast<double>(every))) *
                             every;
        if (step > steps || k == count - 1) step = steps;
        if (out.empty() || step > out.back()) out.push_back(step);
    }
    return out;
}

/// Writes OUT/snapshots/snapshot_KK.csv: the discs around the intruder's path `reach` (the range of
/// x(t) - x(0)).
inline void write_snapshot(const fs::path& out, const intruder::bed& b, const intruder::constants& ph,
                           std::pair<double, double> reach, const talus::particle_set<talus::space2>& p,
                           std::size_t k) {
    const double d = ph.mean_diameter, R = b.particles.radius[b.intruder];
    const auto [lo, hi] = reach;
    const double x0 = b.particles.position[b.intruder].x(), y0 = b.particles.position[b.intruder].y();
    const std::array<double, 3> window{x0 + lo - R - 15.0 * d, x0 + hi + R + 15.0 * d, y0 - R - 15.0 * d};
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& x = p.position[i];
        if (x.x() < window[0] || x.x() > window[1] || x.y() < window[2]) continue;
        rows.push_back({static_cast<double>(p.id[i]), x.x(), x.y(), p.radius[i],
                        p.material[i] == intruder::intruder_material ? 1.0 : 0.0, p.velocity[i].x(),
                        p.velocity[i].y()});
    }
    char name[48];
    std::snprintf(name, sizeof name, "snapshot_%02zu.csv", k);
    fs::create_directories(out / "snapshots");
    talus::io::write_csv(out / "snapshots" / name, {"id", "x", "y", "radius", "intruder", "vx", "vy"}, rows);
}

/// The samples, each also a row of OUT/trajectory.csv (resumable: "<file>.partial" until the run
/// completes), every sample step and at the last; with the stream's length for a checkpoint.
class trajectory_recorder {
public:
    trajectory_recorder(std::vector<intruder::intruder_sample>& samples, fs::path file, std::size_t intruder, double y0,
                        double width, double column, std::uint64_t every)
        : samples_(samples),
          file_(std::move(file)),
          intruder_(intruder),
          y0_(y0),
          width_(width),
          column_(column),
          every_(every) {}

    talus::run::schedule when() const { return talus::run::schedule::every_n(every_); }
    template <class Simulation>
    void start(const Simulation&) {
        if (writer_) return;  // continued by load()
        talus::io::remove_stale_temporaries(file_);
        writer_.emplace(talus::io::csv_writer::resumable(file_, intruder::sample_columns()));
    }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        samples_.push_back(intruder::sample_intruder(sim.particles(), intruder_, sim.time(), y0_, width_, column_));
        writer_->row(intruder::sample_values(samples_.back()));
    }
    template <class Simulation>
    void finish(const Simulation&) {
        writer_->finish();
    }
    void save(talus::io::checkpoint_extra& x) {
        x.put("intruder.samples", intruder::flatten_samples(samples_));
        x.put("intruder.trajectory_bytes", writer_->durable_size());
    }
    void load(const talus::io::checkpoint_extra& x) {
        auto samples = intruder::unflatten_samples(x.get_vector<double>("intruder.samples"));
        const auto bytes = x.get<std::uint64_t>("intruder.trajectory_bytes");
        writer_.emplace(talus::io::csv_writer::resume(file_, intruder::sample_columns(), bytes, samples.size()));
        samples_ = std::move(samples);
    }

private:
    std::vector<intruder::intruder_sample>& samples_;
    fs::path file_;
    std::size_t intruder_;
    double y0_, width_, column_;
    std::uint64_t every_;
    std::optional<talus::io::csv_writer> writer_;
};

/// The bed snapshots for the pictures (write_snapshot) at their steps, and OUT/snapshots/index.csv
/// at the end; which were written is its checkpoint state.
class snapshot_recorder {
public:
    snapshot_recorder(const fs::path& out, const intruder::bed& b, const intruder::constants& ph,
                      std::pair<double, double> reach, std::vector<std::uint64_t> steps)
        : out_(out), bed_(b), physics_(ph), reach_(reach), steps_(std::move(steps)) {}

    talus::run::schedule when() const { return talus::run::schedule::at_steps(steps_); }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        write_snapshot(out_, bed_, physics_, reach_, sim.particles(), next_);
        index_.push_back({static_cast<double>(next_), sim.time(), static_cast<double>(sim.step_count())});
        ++next_;
    }
    template <class Simulation>
    void finish(const Simulation&) {
        if (index_.empty()) return;
        std::string index = "k,t,step\n";  // k and step as integers
        for (const auto& r : index_)
            index += std::to_string(std::llround(r[0])) + "," + talus::io::format_number(r[1]) + "," +
                     std::to_string(std::llround(r[2])) + "\n";
        talus::io::write_file_atomically(out_ / "snapshots" / "index.csv", index);
    }
    void save(talus::io::checkpoint_extra& x) const {
        x.put("intruder.next_snapshot", static_cast<std::uint64_t>(next_));
        std::vector<double> flat;
        for (const auto& r : index_) flat.insert(flat.end(), r.begin(), r.end());
        x.put("intruder.snapshot_index", flat);
    }
    void load(const talus::io::checkpoint_extra& x) {
        const auto next = x.get<std::uint64_t>("intruder.next_snapshot");
        const auto flat = x.get_vector<double>("intruder.snapshot_index");
        index_.clear();
        for (std::size_t r = 0; r + 3 <= flat.size(); r += 3) index_.push_back({flat[r], flat[r + 1], flat[r + 2]});
        next_ = static_cast<std::size_t>(next);
    }

private:
    fs::path out_;
    const intruder::bed& bed_;
    const intruder::constants& physics_;
    std::pair<double, double> reach_;
    std::vector<std::uint64_t> steps_;
    std::size_t next_ = 0;
    std::vector<std::array<double, 3>> index_;
};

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
