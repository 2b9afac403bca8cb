#pragma once
// The `intruder` program (and `drag`, the same program for a dragged intruder): command line,
// presets, bed preparation or loading, the run, and its outputs (trajectory.csv, summary.json,
// snapshots, PNG pictures). The physics is the library's (talus/intruder); main.cpp names the
// simulation type, whose intruder motion decides the drive's flags. Flags and outputs: docs/intruder.md.

#include <talus/io/atomic_file.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>
#include <talus/intruder.hpp>

#include "../common/command_line.hpp"  // one-line refusals
#include "../common/openmp_waits.hpp"  // bounded OpenMP spinning for several threads
#include "../common/interrupt.hpp"     // SIGINT, SIGTERM, SIGHUP: checkpoint and stop
#include "../common/output_paths.hpp"  // output paths checked before any work
#include "../common/progress.hpp"      // progress lines, ETA
#include "../common/run_lock.hpp"      // one run per --out
#include "robust_run.hpp"  // checkpoints, resume, VTK/dump, time-step check, blow-up handling

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <set>
#include <sys/wait.h>
#include <type_traits>
#include <vector>

// The plotting scripts' folder relative to the program's own (build tree: bin/ and share/talus/
// side by side, as installed).
#ifndef INTRUDER_SCRIPT_DIR
#define INTRUDER_SCRIPT_DIR "../share/talus"
#endif

namespace intruder_app {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;
using talus_programs::clock_text;
using talus_programs::progress_line;

/// The program's name, the prefix of its messages ("intruder", "drag"); set by run().
inline std::string& program_name() {
    static std::string name = "intruder";
    return name;
}
inline std::string said(const std::string& text) { return program_name() + ": " + text; }

/// Bad input: one line naming the flag, exit code 2.
struct usage_error : std::runtime_error {
    usage_error(const std::string& flag, const std::string& problem)
        : std::runtime_error(flag.empty() ? problem : flag + ": " + problem) {}
};

/// The sizes and drive a preset fills in for flags that are not given (amplitude and frequency
/// drive an oscillation; speed and ramp_time a drag).
struct preset {
    std::size_t particles;
    double width, depth, intruder_x, duration, amplitude, frequency, speed, ramp_time, dt, sample_every;
    int snapshots;
};

/// demo: a reduced bed with the paper's physics, the paper's rise case (A = 1 m/s, f = 2.5 Hz) for
/// 1 s, the intruder placed so its stroke (12.7 d) is centred, at dt = 5e-7 s: the production step
/// of the science runs, below Gear's ~5.55e-7 s limit with the paper's gamma_t (docs/figures/science/time_step/README.md;
/// under 3 minutes on two busy cores, docs/intruder.md);
/// paper: the paper's bed and run (20,000 discs, W = 200 d, h0 = 37 d, dt = 1e-6 s, 10 s).
/// intruder_x < 0: the middle.
/// A drag (`drag = true`): the same beds, dragged at 0.2 m/s for 1 s (demo) or 0.5 m/s for 1.5 s
/// (paper, 74 d), through a 0.05 s ramp, the path centred in the container.
inline const std::map<std::string, preset>& presets(bool drag) {
    static const double demo_x = 15.0 - 1.0 / (2.0 * std::numbers::pi * 2.5) / 0.01;  // W/2 - A/w, in d
    static const std::map<std::string, preset> oscillating{
        {"demo", {560, 30.0, 11.0, demo_x, 1.0, 1.0, 2.5, 0.0, 0.0, 5e-7, 1e-3, 6}},
        {"paper", {20000, 200.0, 37.0, -1.0, 10.0, 1.0, 2.5, 0.0, 0.0, 1e-6, 1e-3, 8}},
    };
    // W/2 - v (T - ramp / 2) / 2, in d
    static const std::map<std::string, preset> dragged{
        {"demo", {560, 30.0, 11.0, 15.0 - 0.5 * 0.2 * 0.975 / 0.01, 1.0, 0.0, 0.0, 0.2, 0.05, 5e-7, 1e-3, 6}},
        {"paper", {20000, 200.0, 37.0, 100.0 - 0.5 * 0.5 * 1.475 / 0.01, 1.5, 0.0, 0.0, 0.5, 0.05, 1e-6, 1e-3, 8}},
    };
    return drag ? dragged : oscillating;
}

struct settings {
    bool drag = false;  ///< the motion: a one-way drag, not the paper's oscillation
    std::string integrator = "gear";  ///< --integrator (main picks the simulation type with it)
    std::string preset = "demo";
    intruder::constants physics;
    intruder::bed_spec bed;
    intruder::run_settings drive;
    std::optional<fs::path> bed_file, save_bed;
    fs::path out = "intruder-out";
    int snapshots = 6;
    bool quiet = false;
    bool plots = true;
    bool show_config = false;  ///< --print-config
    intruder_robust::options robust;
    std::map<std::string, std::vector<std::string>> given;  ///< the flags on the command line, with their values
    std::shared_ptr<talus_programs::directory_lock> lock;   ///< held on --out while the program runs
};

/// The resolved parameters as key=value lines (--print-config): what a run would use, before any work.
inline void print_config(std::ostream& o, const settings& s) {
    const auto n = [](double v) { return talus::io::format_number(v); };
    const double d = s.physics.mean_diameter;
    o << "preset=" << s.preset << "\n"
      << "particles=" << s.bed.particles << "\n"
      << "width_d=" << n(s.bed.width) << "\n"
      << "depth_d=" << n(s.bed.depth) << "\n"
      << "intruder_x_d=" << (s.bed.intruder_x < 0.0 ? n(0.5 * s.bed.width) : n(s.bed.intruder_x)) << "\n"
      << "seed=" << s.bed.seed << "\n"
      << "bed=" << (s.bed_file ? s.bed_file->string() : std::string()) << "\n"
      << "motion=" << (s.drag ? "drag" : "oscillating") << "\n";
    if (s.drag)
        o << "speed=" << n(s.drive.speed) << "\n"
          << "ramp_time=" << n(s.drive.ramp_time) << "\n";
    else
        o << "amplitude=" << n(s.drive.amplitude) << "\n"
          << "frequency=" << n(s.drive.frequency) << "\n";
    o << "duration=" << n(s.drive.duration) << "\n"
      << "dt=" << n(s.drive.dt) << "\n"
      << "steps=" << std::llround(s.drive.duration / s.drive.dt) << "\n"
      << "sample_every=" << n(s.drive.sample_every) << "\n"
      << "snapshots=" << s.snapshots << "\n"
      << "threads=" << s.drive.threads << "\n"
      << "omp_waits=" << talus_programs::omp_waits() << "\n"
      << "out=" << s.out.string() << "\n"
      << "mean_diameter=" << n(d) << "\n"
      << "diameter_min=" << n(d * (1.0 - s.physics.diameter_spread)) << "\n"
      << "diameter_max=" << n(d * (1.0 + s.physics.diameter_spread)) << "\n"
      << "bed_density=" << n(s.physics.bed_density) << "\n"
      << "bed_disc_mass_mean_diameter=" << n(s.physics.body.mass(0.5 * d, s.physics.bed_density)) << "\n"
      << "intruder_density=" << n(s.physics.intruder_density) << "\n"
      << "intruder_mass=" << n(s.physics.intruder_mass()) << "\n"
      << "intruder_diameter_d=" << n(s.physics.intruder_diameter / d) << "\n"
      << "young_modulus=" << n(s.physics.young_modulus) << "\n"
      << "poisson_ratio=" << n(s.physics.poisson_ratio) << "\n"
      << "damping_time=" << n(s.physics.damping_time) << "\n"
      << "tangential_damping=" << n(s.physics.tangential_damping) << "\n"
      << "friction_bed=" << n(s.physics.friction_bed) << "\n"
      << "friction_intruder=" << n(s.physics.friction_intruder) << "\n"
      << "friction_wall=" << n(s.physics.friction_wall) << "\n"
      << "gravity=" << n(s.physics.gravity) << "\n"
      << "rest_energy=" << n(s.bed.rest_energy) << "\n"
      << "integrator=" << s.integrator << "\n"
      << "checkpoint=" << (s.robust.checkpoint ? s.robust.checkpoint->string() : (s.out / "run.checkpoint").string()) << "\n"
      << "resume=" << (s.robust.resume ? s.robust.resume->string() : std::string()) << "\n";
}

/// Parses and validates `args` (the command line without the program's name); touches no file.
/// Returns nullopt after --help and --version. `drag`: the drive's flags are --speed and
/// --ramp-time, not --amplitude and --frequency.
inline std::optional<settings> parse_arguments(std::vector<std::string> args, bool drag) {
    settings s;
    s.drag = drag;
    CLI::App app{drag ? "Intruder dragged through a 2D granular bed: prepares or loads a settled bed (as the intruder "
                        "program does), drags the intruder one way at v_x = v after a half-cosine ramp, and writes "
                        "trajectory.csv, summary.json and PNG pictures to --out."
                      : "Oscillating intruder in a 2D granular bed (Huang, Ran, Blumenfeld): prepares or loads a settled "
                        "bed, drives the intruder at v_x = A sin(2 pi f t), and writes trajectory.csv, summary.json and "
                        "PNG pictures to --out.",
                 program_name()};
    std::string preset_name = "demo";
    long long particles = 0;
    double width = 0, depth = 0, duration = 0, amplitude = 0, frequency = 0, speed = 0, ramp_time = 0, dt = 0, sample_every = 0,
           intruder_x = 0;
    std::string seed = "1";
    int threads = 1, snapshots = 0;
    std::string bed_file, save_bed, out = program_name() + "-out";
    bool no_plots = false, show_config = false;

    auto* o_preset = app.add_option("--preset", preset_name,
                                    drag ? "demo (reduced bed, default) or paper (20,000 discs, 1.5 s)"
                                         : "demo (reduced bed, default) or paper (20,000 discs, 10 s)");
    CLI::Option *o_amplitude = nullptr, *o_frequency = nullptr, *o_speed = nullptr, *o_ramp_time = nullptr;
    if (drag) {
        o_speed = app.add_option("--speed", speed, "v: drag velocity [m/s], negative towards the left wall (demo 0.2, paper 0.5)");
        o_ramp_time = app.add_option("--ramp-time", ramp_time, "time to reach v through a half-cosine ramp [s] (preset: 0.05; 0: at once)");
    } else {
        o_amplitude = app.add_option("--amplitude", amplitude, "A: velocity amplitude [m/s] (preset: 1)");
        o_frequency = app.add_option("--frequency", frequency, "f: drive frequency [Hz] (preset: 2.5)");
    }
    auto* o_duration = app.add_option("--duration", duration, drag ? "simulated time [s] (demo 1, paper 1.5); 0 prepares (and with --save-bed saves) the bed only"
                                          : "simulated time [s] (demo 1, paper 10); 0 prepares (and with --save-bed saves) the bed only");
    auto* o_dt = app.add_option("--dt", dt, "time step [s] (demo 5e-7; paper 1e-6, the paper's; verlet-implicit: 2e-5 up to 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above)");
    app.add_option("--integrator", s.integrator, talus_programs::integrator_help)
        ->check(CLI::IsMember(talus_programs::integrator_names))
        ->capture_default_str();
    auto* o_particles = app.add_option("--particles", particles, "bed discs (demo 560, paper 20000)");
    auto* o_width = app.add_option("--width", width, "container width in mean diameters d (demo 30, paper 200)");
    auto* o_depth = app.add_option("--depth", depth, "intruder centre below the free surface, in d (demo 11, paper 37)");
    auto* o_seed = app.add_option("--bed-seed", seed, "random seed of the bed preparation (unsigned integer, default 1)");
    auto* o_intruder_x = app.add_option("--intruder-x", intruder_x, drag ? "intruder centre from the left wall, in d (presets: demo 5.25, paper 63.1, centring the path; otherwise the middle)" : "intruder centre from the left wall, in d (demo: 8.63, centring its stroke; otherwise the middle)");
    auto* o_bed = app.add_option("--bed", bed_file, "start from a saved bed (LAMMPS data file; default: prepare one, or reuse OUT/bed.data when its parameters match)");
    auto* o_save_bed = app.add_option("--save-bed", save_bed, "also save the prepared bed to this file (default: only OUT/bed.data)");
    app.add_option("--out", out, "output directory (default " + out + ")");
    app.add_option("--threads", threads, "worker threads (default 1; results do not depend on it)");
    auto* o_sample = app.add_option("--sample-every", sample_every, "simulated time between trajectory samples [s] (preset: 1e-3)");
    auto* o_snapshots = app.add_option("--snapshots", snapshots, "bed snapshots for the pictures, evenly spaced in time (demo 6, paper 8)");
    app.add_flag("--quiet", s.quiet, "no progress line");
    app.add_flag("--no-plots", no_plots, "do not call the plotting script");
    app.add_flag("--print-config", show_config, "print the resolved parameters as key=value lines and exit 0 (runs nothing, writes nothing)");

    intruder_robust::add_options(app, s.robust);
    talus_programs::add_version_flag(app, program_name());
    try {
        std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
        app.parse(args);
    } catch (const CLI::CallForHelp& e) {
        app.exit(e);
        return std::nullopt;
    } catch (const CLI::CallForVersion& e) {
        app.exit(e);
        return std::nullopt;
    } catch (const CLI::ParseError& e) {
        throw usage_error("", talus_programs::one_line(e.what()));
    }
    for (const CLI::Option* o : app.get_options())  // a flag has no values
        if (o->count() > 0) s.given[o->get_name()] = o->get_expected_max() == 0 ? std::vector<std::string>{} : o->results();

    const auto it = presets(drag).find(preset_name);
    if (it == presets(drag).end()) throw usage_error("--preset", "unknown preset '" + preset_name + "' (demo or paper)");
    const preset& p = it->second;
    s.preset = preset_name;
    auto given = [](const CLI::Option* o) { return o && o->count() > 0; };
    (void)o_preset;

    // Bed.
    if (given(o_bed)) {
        for (const auto* o : {o_particles, o_width, o_depth, o_seed, o_intruder_x})
            if (given(o)) throw usage_error(o->get_name(), "the bed file fixes the bed; drop " + o->get_name() + " or --bed");
        s.bed_file = fs::path(bed_file);
        std::error_code ec;
        if (!fs::is_regular_file(*s.bed_file, ec) || !std::ifstream(*s.bed_file))
            throw usage_error("--bed", "cannot read '" + bed_file + "'");
    }
    if (given(o_particles)) talus::require_integer_in_range("--particles", particles, 1, 50'000'000);
    s.bed.particles = given(o_particles) ? static_cast<std::size_t>(particles) : p.particles;
    s.bed.width = given(o_width) ? width : p.width;
    s.bed.depth = given(o_depth) ? depth : p.depth;
    if (!talus::io::parse_integer(seed, s.bed.seed))
        throw usage_error("--bed-seed", "must be an integer in 0.." + std::to_string(UINT64_MAX) + ", got '" + seed + "'");
    // A preset's intruder position belongs to its own bed size.
    s.bed.intruder_x = given(o_intruder_x) ? intruder_x : given(o_width) ? -1.0 : p.intruder_x;
    talus::require_positive("--width", s.bed.width);
    if (s.bed.width < 3.0 + s.physics.intruder_diameter / s.physics.mean_diameter)
        throw usage_error("--width", "must be at least " +
                                         talus::io::format_number(3.0 + s.physics.intruder_diameter / s.physics.mean_diameter) +
                                         " d to hold the intruder and a disc beside it, got " + talus::io::format_number(s.bed.width));
    talus::require_positive("--depth", s.bed.depth);
    if (given(o_intruder_x)) talus::require_non_negative("--intruder-x", intruder_x);

    // Drive.
    s.drive.amplitude = given(o_amplitude) ? amplitude : p.amplitude;
    s.drive.frequency = given(o_frequency) ? frequency : p.frequency;
    s.drive.speed = given(o_speed) ? speed : p.speed;
    s.drive.ramp_time = given(o_ramp_time) ? ramp_time : p.ramp_time;
    s.drive.duration = given(o_duration) ? duration : p.duration;
    s.drive.dt = given(o_dt)                         ? dt
                 : s.integrator == "verlet-implicit" ? talus_programs::implicit_friction_dt(drag ? s.drive.speed : s.drive.amplitude)
                                                     : p.dt;
    s.drive.sample_every = given(o_sample) ? sample_every : p.sample_every;
    // The motion's own checks (run() names the flag of the field they name).
    if (drag) intruder::intruder_motion<talus::drive::constant_velocity>::validate(s.drive);
    else intruder::intruder_motion<talus::drive::sinusoid>::validate(s.drive);
    talus::require_non_negative("--duration", s.drive.duration);
    talus::require_positive("--dt", s.drive.dt);
    // No fixed upper bound: the time-step check against the bed's contact time decides (run()).
    if (s.drive.duration / s.drive.dt > 1e12) throw usage_error("--duration", "more than 1e12 steps of --dt");
    talus::require_positive("--sample-every", s.drive.sample_every);
    if (s.drive.sample_every < s.drive.dt * (1.0 - 1e-9)) throw usage_error("--sample-every", "must not be shorter than --dt");
    talus::require_integer_in_range("--threads", threads, 1, 1024);
    s.drive.threads = s.bed.threads = threads;
    s.bed.scale_to_young_modulus(s.physics.young_modulus);  // a stiffer bed needs shorter steps and damping to settle
    // The bed's rest check runs at the smaller of its own step and the run's.
    s.bed.check_dt = std::min(s.bed.check_dt, s.drive.dt);
    s.snapshots = given(o_snapshots) ? snapshots : p.snapshots;
    talus::require_integer_in_range("--snapshots", s.snapshots, 0, 100);
    s.plots = !no_plots;
    intruder_robust::validate(s.robust, s.drive.dt);
    s.show_config = show_config;
    s.out = fs::path(out);
    if (given(o_save_bed)) s.save_bed = fs::path(save_bed);
    if (s.robust.resume && s.drive.duration == 0.0) throw usage_error("--resume", "--duration 0 leaves nothing to continue");
    return s;
}

/// Flags that may differ between a run and its --resume: they change neither the physics nor the outputs.
inline bool may_change_on_resume(const std::string& flag) {
    static const std::set<std::string> flags{"--resume", "--threads", "--quiet", "--no-plots", "--print-config", "--force"};
    return flags.count(flag) != 0;
}
inline bool is_path_flag(const std::string& flag) {
    return flag == "--bed" || flag == "--out" || flag == "--checkpoint" || flag == "--save-bed";
}
inline std::string absolute_text(const std::string& path) { return fs::absolute(fs::path(path)).lexically_normal().string(); }

/// The run's flags as a checkpoint keeps them (one token per line): everything but this command's
/// own (--resume, --threads, --quiet, --no-plots, --print-config), paths absolute, and --out always,
/// so that `--resume FILE` alone, from any folder, continues the same run (--force included).
inline std::string saved_arguments(const settings& s) {
    std::string text;
    const auto token = [&](const std::string& t) { text += t + "\n"; };
    for (const auto& [flag, values] : s.given) {
        if ((may_change_on_resume(flag) && flag != "--force") || flag == "--out") continue;
        token(flag);
        for (const auto& v : values) token(is_path_flag(flag) ? absolute_text(v) : v);
    }
    token("--out");
    token(absolute_text(s.out.string()));
    return text;
}

inline std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::size_t begin = 0;
    for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) out.push_back(text.substr(begin, end - begin));
    return out;
}

/// With --resume FILE of a checkpoint that carries its run's flags: the run's settings, with the
/// flags that may change taken from this command line; any other flag given here must repeat the
/// run's value (a different one is refused, naming it). Without such a record (an older file): as given.
inline settings merge_with_checkpoint(settings now, bool drag) {
    talus::io::checkpoint_extra extra;
    try {
        extra = talus::io::read_checkpoint_extra(*now.robust.resume);
    } catch (const talus::invalid_parameter& e) {
        throw intruder_robust::resume_refusal(*now.robust.resume, e);
    }
    if (!extra.contains("intruder.arguments")) return now;
    const std::string file = now.robust.resume->string();
    const std::string program = extra.contains("intruder.program") ? extra.get_string("intruder.program") : program_name();
    if (program != program_name())
        throw usage_error("--resume", file + ": a checkpoint of a '" + program + "' run: continue it with " + program + " --resume " + file);
    std::vector<std::string> args = split_lines(extra.get_string("intruder.arguments"));
    auto original = parse_arguments(args, drag);
    if (!original) throw usage_error("--resume", file + ": the stored flags ask for help");
    const auto same = [&](const std::string& flag, const std::vector<std::string>& a, const std::vector<std::string>& b) {
        if (!is_path_flag(flag)) return a == b;
        if (a.size() != b.size()) return false;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (absolute_text(a[k]) != absolute_text(b[k])) return false;
        return true;
    };
    for (const auto& [flag, values] : now.given) {
        if (may_change_on_resume(flag)) continue;
        const auto it = original->given.find(flag);
        if (it != original->given.end() && same(flag, values, it->second)) continue;
        std::string was;
        if (it != original->given.end())
            for (const auto& v : it->second) was += " " + v;
        throw usage_error(flag, it == original->given.end()
                                    ? "the interrupted run was started without it; --resume FILE continues the run as it was started "
                                      "(only --threads, --quiet, --no-plots, --force may be given)"
                                    : "the interrupted run was started with " + flag + was +
                                          "; --resume FILE continues the run as it was started (drop " + flag + ")");
    }
    for (const auto& [flag, values] : now.given) {
        if (!may_change_on_resume(flag) || original->given.count(flag)) continue;  // --force: once
        args.push_back(flag);
        args.insert(args.end(), values.begin(), values.end());
    }
    auto merged = parse_arguments(args, drag);
    if (!merged) throw usage_error("--resume", file + ": the stored flags ask for help");
    return std::move(*merged);
}

/// The output directory this process made or locked: a refused run (exit 2) takes them back.
struct output_claim {
    fs::path dir;
    bool created = false, locked = false;
};
inline output_claim& claimed_output() {
    static output_claim claim;
    return claim;
}
inline void release_claimed_output() {
    auto& c = claimed_output();
    std::error_code ec;
    if (c.locked) fs::remove(c.dir / ".run.lock", ec);
    if (c.created && fs::is_empty(c.dir, ec)) fs::remove(c.dir, ec);
    c = {};
}

/// Makes --out (and takes its run lock), checks every output path, and clears what an earlier
/// run left there; before any work.
inline void prepare_outputs(settings& s) {
    const std::string out = s.out.string();
    std::error_code ec;
    claimed_output() = {s.out, !fs::exists(s.out, ec), false};
    talus_programs::prepare_output_directory("--out", s.out);
    std::string holder;
    auto lock = talus_programs::directory_lock::try_acquire(s.out, holder);
    if (!lock) throw usage_error("--out", talus_programs::locked_message(s.out, holder));
    s.lock = std::make_shared<talus_programs::directory_lock>(std::move(*lock));
    claimed_output().locked = true;
    if (s.save_bed) talus_programs::check_output_file("--save-bed", *s.save_bed);
    if (!s.robust.checkpoint) {
        s.robust.checkpoint = s.out / "run.checkpoint";
        s.robust.checkpoint_by_default = true;
    }
    intruder_robust::validate_paths(s.robust);
    // Writers killed earlier left hidden temporaries; the lock says no other process owns them.
    for (const fs::path& dir : {s.out, s.out / "vtk", s.out / "snapshots"}) talus::io::remove_stale_temporaries_in(dir);
    if (s.robust.resume || s.drive.duration == 0.0) return;
    if (s.robust.checkpoint_by_default && fs::exists(*s.robust.checkpoint, ec))
        throw usage_error("--out", "'" + out + "' holds an interrupted run: continue it with " + program_name() + " --resume " +
                                       s.robust.checkpoint->string() + ", or delete that file to start over");
    // A new run owns these names in --out (bed.data stays: it is the bed cache, checked by key).
    std::string cleared;
    for (const char* name : {"trajectory.csv", "trajectory.csv.partial", "summary.json", "particles.dump", "particles.dump.partial",
                             "particles.pvd", "vtk", "snapshots", "rise.png", "snapshots.png", "last_good.checkpoint", "last_good.vtp"}) {
        const fs::path path = s.out / name;
        if (!fs::exists(fs::symlink_status(path, ec))) continue;
        fs::remove_all(path, ec);
        if (ec) throw usage_error("--out", "cannot remove the earlier run's '" + path.string() + "': " + ec.message());
        cleared += std::string(cleared.empty() ? "" : ", ") + name + (fs::path(name).has_extension() ? "" : "/");
    }
    if (!cleared.empty() && !s.quiet) std::cerr << said("cleared the earlier run's outputs in ") << out << ": " << cleared << "\n";
}

/// Parses and validates the command line, merges a --resume checkpoint's flags and prepares the
/// output directory. Returns nullopt after --help, --version and --print-config.
inline std::optional<settings> parse(int argc, char** argv, bool drag = false) {
    auto parsed = parse_arguments(std::vector<std::string>(argv + 1, argv + argc), drag);
    if (!parsed) return std::nullopt;
    settings s = std::move(*parsed);
    if (s.robust.resume) s = merge_with_checkpoint(std::move(s), drag);
    talus_programs::prefer_bounded_spinning(s.drive.threads, argv);  // before anything is written
    if (s.show_config) {
        print_config(std::cout, s);
        return std::nullopt;
    }
    prepare_outputs(s);
    s.robust.program = program_name();
    s.robust.arguments = saved_arguments(s);
    if (s.drive.duration == 0.0 && !s.save_bed && !s.quiet)
        std::cerr << said("--duration 0 without --save-bed: the bed is prepared and kept in ") << (s.out / "bed.data").string() << " only\n";
    return s;
}

// --- the bed ----------------------------------------------------------------------------

/// A fingerprint of everything that determines a prepared bed (a cached bed is reused only if it matches).
inline std::string bed_key(const intruder::constants& ph, const intruder::bed_spec& b) {
    std::ostringstream o;
    auto put = [&](double v) { o << talus::io::format_number(v) << ' '; };
    o << "v2 " << b.particles << ' ' << b.seed << ' ' << b.max_placement_attempts << ' ';
    for (double v : {b.width, b.depth, b.depth_tolerance, b.intruder_x, b.lattice_spacing, b.deposit_speed,
                     b.settle_damping_time, b.pour_tangential_damping, b.pour_dt, b.pour_energy, b.relax_dt,
                     b.relax_energy, b.relax_quiet_time, b.rest_energy, b.check_dt, b.check_time, b.max_stage_time, b.check_every,
                     b.surface_column})
        put(v);
    for (double v : {ph.mean_diameter, ph.diameter_spread, ph.bed_density, ph.intruder_diameter, ph.intruder_density,
                     ph.young_modulus, ph.poisson_ratio, ph.damping_time, ph.tangential_damping, ph.friction_bed,
                     ph.friction_intruder, ph.friction_wall, ph.tangential_stiffness, ph.gravity})
        put(v);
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

// --- output -------------------------------------------------------------------------------

/// The run's progress line: simulated time, %, steps/s, ETA.
class run_progress {
public:
    run_progress(progress_line& line, double dt) : line_(line), dt_(dt) {}
    void operator()(double t, std::uint64_t step, std::uint64_t steps) {
        rate_.update(step);
        char b[200];
        std::snprintf(b, sizeof b, "%s: run  t = %.4f / %.4g s  %5.1f %%  %.0f steps/s  ETA %s", program_name().c_str(), t,
                      static_cast<double>(steps) * dt_,
                      steps ? 100.0 * static_cast<double>(step) / static_cast<double>(steps) : 100.0,
                      rate_.per_second(), clock_text(rate_.eta_seconds(steps)).c_str());
        line_.show(b, step == steps);
    }

private:
    progress_line& line_;
    double dt_;
    talus_programs::step_rate rate_;
};

inline nlohmann::json physics_json(const intruder::constants& ph) {
    return {{"mean_diameter", ph.mean_diameter},       {"diameter_range", {ph.mean_diameter * (1 - ph.diameter_spread), ph.mean_diameter * (1 + ph.diameter_spread)}},
            {"bed_density", ph.bed_density},           {"intruder_diameter", ph.intruder_diameter},
            {"intruder_density", ph.intruder_density}, {"intruder_mass", ph.intruder_mass()},
            {"bed_disc_mass_mean_diameter", ph.body.mass(0.5 * ph.mean_diameter, ph.bed_density)},
            {"young_modulus", ph.young_modulus},       {"poisson_ratio", ph.poisson_ratio},
            {"damping_time", ph.damping_time},         {"tangential_damping", ph.tangential_damping},
            {"friction_bed", ph.friction_bed},         {"friction_intruder", ph.friction_intruder},
            {"friction_wall", ph.friction_wall},       {"gravity", ph.gravity},
            {"intruder_inertia", "2/5 M R^2 (sphere), rotation free"}};
}

inline nlohmann::json bed_json(const intruder::bed_metrics& m, const intruder::constants& ph, const bed_origin& origin) {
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
        j["preparation"] = {{"wall_time", r.wall_seconds}, {"simulated_time", r.settle_time}, {"steps", r.settle_steps},
                            {"placement_attempts", r.placement_attempts}, {"moved_discs", r.moved_discs},
                            {"depth_errors", r.depth_errors}};
    }
    return j;
}

/// The plotting script: $INTRUDER_PLOT_SCRIPT, else plot_intruder.py in INTRUDER_SCRIPT_DIR
/// relative to this program's folder (so an installed or moved program finds its own).
inline fs::path plot_script() {
    const char* env = std::getenv("INTRUDER_PLOT_SCRIPT");
    if (env && *env) return fs::path(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return (exe.parent_path() / INTRUDER_SCRIPT_DIR / "plot_intruder.py").lexically_normal();
}

/// A wait status from std::system in words.
inline std::string wait_status_text(int status, const std::string& python) {
    if (status == -1) return "could not start a shell";
    if (WIFEXITED(status)) {
        const int code = WEXITSTATUS(status);
        return "exit status " + std::to_string(code) + (code == 127 ? ": " + python + " not found" : std::string());
    }
    if (WIFSIGNALED(status)) return "killed by " + talus_programs::interrupted::signal_name(WTERMSIG(status));
    return "wait status " + std::to_string(status);
}

/// Runs the plotting script on the output directory; false (with a warning) when it fails.
inline bool make_plots(const fs::path& out, bool quiet) {
    const fs::path script = plot_script();
    const char* python_env = std::getenv("INTRUDER_PYTHON");
    const std::string python = python_env && *python_env ? python_env : "/usr/bin/python3";
    std::error_code ec;
    if (!fs::is_regular_file(script, ec)) {
        std::cerr << said("warning: plotting script ") << script << " not found; no pictures\n";
        return false;
    }
    if (python.find('/') != std::string::npos && ::access(python.c_str(), X_OK) != 0) {
        std::cerr << said("warning: the plotting script's python ") << python << " is not an executable file; no pictures\n";
        return false;
    }
    auto quote = [](const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    };
    const std::string command = quote(python) + " " + quote(script.string()) + " " + quote(out.string()) +
                                (quiet ? " > /dev/null" : "");
    const int status = std::system(command.c_str());
    if (status != 0) {
        std::cerr << said("warning: the plotting script failed (") << wait_status_text(status, python) << "); no pictures\n";
        return false;
    }
    return true;
}

/// The whole program for the simulation type `Simulation`; returns the exit status. Its intruder
/// motion picks the drive's flags: a `drive::drag` gives --speed and --ramp-time. `program`: the name
/// in messages and in summary.json.
template <intruder::intruder_system Simulation>
int run(int argc, char** argv, const std::string& model_name, const std::string& program = "intruder") {
    using profile = intruder::motion_profile_t<Simulation>;
    constexpr bool drag = std::is_same_v<profile, talus::drive::constant_velocity>;
    static_assert(drag || std::is_same_v<profile, talus::drive::sinusoid>, "the intruder program knows the oscillation and the drag");
    program_name() = program;
    // The copy of an input bed kept with the results; taken back when the input is refused (exit 2),
    // so that bad input leaves no files.
    std::optional<fs::path> bed_copy;
    const auto refused = [&] {
        std::error_code ec;
        if (bed_copy) fs::remove(*bed_copy, ec);
        release_claimed_output();
        return 2;
    };
    // Outside the try: an error ends the progress line before it is printed.
    std::optional<progress_line> progress_holder;
    const auto end_progress = [&] {
        if (progress_holder) progress_holder->done();
    };
    talus_programs::catch_interrupts();
    try {
        const auto parsed = parse(argc, argv, drag);
        if (!parsed) return 0;
        const settings& s = *parsed;
        progress_line& progress = progress_holder.emplace(!s.quiet);
        const auto program_start = std::chrono::steady_clock::now();

        // The bed: loaded, cached in the output directory, or prepared.
        intruder::bed b;
        bed_origin origin;
        const std::string key = bed_key(s.physics, s.bed);
        // The time-step check, on the planned bed before a bed is prepared (or reused: a cached bed
        // has the same spec), on the file's bed after loading it. Warnings go out even with --quiet.
        std::vector<std::string> time_step_notes;
        if (s.drive.duration > 0.0 && !s.bed_file)
            time_step_notes = intruder_robust::check_time_step<Simulation>(s.physics, talus_programs::planned_bed(s.physics, s.bed), s.drive,
                                                                          s.robust.force);
        const fs::path cached = s.out / "bed.data";
        if (s.bed_file) {
            try {
                b = intruder::load_bed(*s.bed_file);
            } catch (const talus::invalid_parameter& e) {
                throw usage_error("--bed", e.what());
            }
            origin = {"loaded", *s.bed_file, std::nullopt};
            // Keep the bed that was run with the results (its title, hence its key, unchanged).
            std::error_code ec;
            if (!fs::equivalent(*s.bed_file, cached, ec)) {
                if (!fs::exists(cached, ec)) bed_copy = cached;
                intruder::save_bed(cached, b, first_line(*s.bed_file));
            }
        } else if (first_line(cached).find("key=" + key + " ") != std::string::npos) {
            b = intruder::load_bed(cached);
            origin = {"cached", cached, std::nullopt};
            progress.note(said("reusing the bed in ") + cached.string() + " (same parameters; delete it to prepare anew)");
        } else {
            // Refuse a bed or a stroke that cannot work before spending time on the bed.
            intruder::check_bed_spec(s.physics, s.bed);
            if (s.drive.duration > 0.0) {
                intruder::bed planned;
                planned.width = s.bed.width * s.physics.mean_diameter;
                const double x0 = (s.bed.intruder_x < 0.0 ? 0.5 * s.bed.width : s.bed.intruder_x) * s.physics.mean_diameter;
                planned.intruder = planned.particles.add(Eigen::Vector2d(x0, 0.0), s.physics.intruder_radius(),
                                                         s.physics.intruder_density, intruder::intruder_material, s.physics.body);
                intruder::check_stroke<profile>(planned, s.physics, s.drive);
            }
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
            b = std::move(prepared);
            talus::io::remove_stale_temporaries(cached);
            intruder::save_bed(cached, b, bed_title(key, s.bed));
            origin = {"prepared", cached, report};
            char line[200];
            std::snprintf(line, sizeof line, "%s: bed ready in %s: height %.2f d, intruder depth %.2f d", program_name().c_str(),
                          clock_text(report.wall_seconds).c_str(), report.metrics.bed_height / s.physics.mean_diameter,
                          report.metrics.depth / s.physics.mean_diameter);
            progress.note(line);
        }
        if (s.save_bed) intruder::save_bed(*s.save_bed, b, bed_title(key, s.bed));
        const auto metrics = intruder::measure(b, s.bed.surface_column * s.physics.mean_diameter);

        const nlohmann::json motion = drag ? nlohmann::json{{"motion", "drag"}, {"speed", s.drive.speed}, {"ramp_time", s.drive.ramp_time}}
                                           : nlohmann::json{{"motion", "oscillating"}, {"amplitude", s.drive.amplitude},
                                                            {"frequency", s.drive.frequency}};
        nlohmann::json summary{{"program", program_name()},
                               {"preset", s.preset},
                               {"model", model_name},
                               {"parameters",
                                {{"duration", s.drive.duration},
                                 {"dt", s.drive.dt},
                                 {"integrator", s.integrator},
                                 {"sample_every", s.drive.sample_every},
                                 {"particles", metrics.bed_particles},
                                 {"width_d", metrics.width / s.physics.mean_diameter},
                                 {"depth_target_d", s.bed_file ? nlohmann::json(nullptr) : nlohmann::json(s.bed.depth)},
                                 {"seed", s.bed_file ? nlohmann::json(nullptr) : nlohmann::json(s.bed.seed)},
                                 {"threads", s.drive.threads},
                                 {"omp_waits", talus_programs::omp_waits()},
                                 {"physics", physics_json(s.physics)}}},
                               {"bed", bed_json(metrics, s.physics, origin)},
                               {"bed_height", metrics.bed_height},
                               {"free_surface", metrics.free_surface},
                               {"depth", metrics.depth}};
        summary["parameters"].update(motion);
        if (s.save_bed) summary["saved_bed"] = s.save_bed->string();

        if (s.drive.duration > 0.0) {
            intruder::check_stroke<profile>(b, s.physics, s.drive);
            intruder::run_result result;
            if (s.bed_file) time_step_notes = intruder_robust::check_time_step<Simulation>(s.physics, b, s.drive, s.robust.force);
            for (const auto& line : time_step_notes) {
                progress.done();
                std::cerr << said(line) << "\n";  // also with --quiet
            }
            result = intruder_robust::run<Simulation>(s.physics, b, s.drive, s.robust, s.out, s.snapshots, s.bed.surface_column,
                                                      run_progress(progress, s.drive.dt));
            progress.done();
            const auto& a = result.analysis;
            summary["initial_rise_rate"] = a.initial_rise_rate;
            summary["initial_rise_rate_fit"] = a.initial_rise_rate_fit;
            summary["initial_window"] = a.initial_window;
            summary["final_rise"] = a.final_rise;
            summary["final_rate"] = a.final_rate;
            summary["max_rise"] = a.max_rise;
            summary["min_rise"] = a.min_rise;
            summary["status"] = std::string(intruder::to_string(a.status));
            summary["surface_time"] = std::isnan(a.surface_time) ? nlohmann::json(nullptr) : nlohmann::json(a.surface_time);
            summary["steps"] = result.steps;
            summary["run_wall_time"] = result.wall_seconds;
            summary["steps_per_s"] = result.steps_per_second;
            summary["particle_steps_per_s"] = result.particle_steps_per_second;
            summary["stroke"] = {result.stroke_lower, result.stroke_upper};
            summary["files"] = {{"trajectory", "trajectory.csv"}, {"bed", "bed.data"}};
        } else {
            summary["status"] = "bed_only";
        }
        summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - program_start).count();
        talus::io::write_file_atomically(s.out / "summary.json", summary.dump(2) + "\n");

        if (s.drive.duration > 0.0 && s.plots && make_plots(s.out, s.quiet)) {
            summary["pictures"] = {"rise.png", "snapshots.png"};
            summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - program_start).count();
            talus::io::write_file_atomically(s.out / "summary.json", summary.dump(2) + "\n");
        }
        if (!s.quiet) {
            std::cerr << said("wrote ") << s.out.string() << "/summary.json";
            if (summary.contains("status") && summary["status"] != "bed_only")
                std::cerr << " (status " << summary["status"].get<std::string>() << ", initial rise rate "
                          << talus::io::format_number(summary["initial_rise_rate"].get<double>()) << " m/s, final rise "
                          << talus::io::format_number(summary["final_rise"].get<double>()) << " m)";
            std::cerr << "\n";
        }
        return 0;
    } catch (const talus_programs::interrupted& e) {
        end_progress();
        std::cerr << said(e.what());
        if (e.checkpoint.empty()) std::cerr << "; nothing to resume\n";
        else std::cerr << "; the run is saved in " << e.checkpoint << ": continue it with " << program_name() << " --resume " << e.checkpoint << "\n";
        return e.exit_code();
    } catch (const usage_error& e) {
        end_progress();
        std::cerr << said(e.what()) << "\n";
        return refused();
    } catch (const talus::invalid_parameter& e) {
        // Name the flag when the library names one of its parameters.
        static const std::map<std::string, std::string> flags{
            {"depth", "--depth"},         {"width", "--width"},         {"intruder x", "--intruder-x"},
            {"particles", "--particles"}, {"amplitude", "--amplitude"}, {"frequency", "--frequency"},
            {"duration", "--duration"},   {"dt", "--dt"},               {"sample every", "--sample-every"},
            {"threads", "--threads"},     {"speed", "--speed"},         {"ramp time", "--ramp-time"}};
        const auto flag = flags.find(e.parameter());
        const std::string message = e.what();
        end_progress();
        std::cerr << program_name() << ": "
                  << (flag == flags.end() ? message : flag->second + message.substr(e.parameter().size())) << "\n";
        return refused();
    } catch (const talus::simulation_failure& e) {
        end_progress();
        std::cerr << said("simulation failed: ") << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        end_progress();
        std::cerr << said("error: ") << e.what() << "\n";
        return 1;
    }
}

}  // namespace intruder_app
