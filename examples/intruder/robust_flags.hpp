#pragma once
// The intruder program's robustness flags (checkpoints, resume, VTK and dump intervals, --force)
// and their checks; docs/robustness.md, "The intruder program".

#include <talus/core/error.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <system_error>

namespace intruder_robust {

namespace fs = std::filesystem;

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

}  // namespace intruder_robust
