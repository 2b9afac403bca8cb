#pragma once
// The program's run for a simulation type: the command line, the bed, the run, summary.json, the
// figure step; every failure one line with its exit status.

#include "bed_source.hpp"
#include "figures.hpp"
#include "flags.hpp"
#include "output_dir.hpp"
#include "program.hpp"
#include "resume.hpp"
#include "settings.hpp"
#include "summary.hpp"

#include "../common/interrupt.hpp"        // SIGINT, SIGTERM, SIGHUP: checkpoint and stop
#include "../common/openmp_waits.hpp"     // bounded OpenMP spinning for several threads
#include "../common/parameter_flags.hpp"  // a library refusal names the flag
#include "../common/progress.hpp"         // progress lines, ETA
#include "../common/time_step_check.hpp"  // planned_bed
#include "robust_run.hpp"                 // checkpoints, resume, VTK/dump, time-step check, blow-up handling

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace intruder_app {

/// Parses and validates the command line, merges a --resume checkpoint's flags and prepares the
/// output directory. Returns nullopt after --help, --version and --print-config.
template <class Profile>
std::optional<settings> parse(int argc, char** argv) {
    auto parsed = parse_arguments<Profile>(std::vector<std::string>(argv + 1, argv + argc));
    if (!parsed) return std::nullopt;
    settings s = std::move(*parsed);
    if (s.robust.resume) s = merge_with_checkpoint<Profile>(std::move(s));
    talus_programs::prefer_bounded_spinning(s.drive.threads, argv);  // before anything is written
    if (s.show_config) {
        print_config<Profile>(std::cout, s);
        return std::nullopt;
    }
    prepare_outputs(s);
    s.robust.program = program_name();
    s.robust.arguments = saved_arguments(s);
    if (s.drive.duration == 0.0 && !s.save_bed && !s.quiet)
        std::cerr << said("--duration 0 without --save-bed: the bed is prepared and kept in ")
                  << (s.out / "bed.data").string() << " only\n";
    return s;
}

/// The run's progress line: simulated time, %, steps/s, ETA.
class run_progress {
public:
    run_progress(talus_programs::progress_line& line, double dt) : line_(line), dt_(dt) {}
    void operator()(double t, std::uint64_t step, std::uint64_t steps) {
        rate_.update(step);
        char b[200];
        std::snprintf(b, sizeof b, "%s: run  t = %.4f / %.4g s  %5.1f %%  %.0f steps/s  ETA %s", program_name().c_str(),
                      t, static_cast<double>(steps) * dt_,
                      steps ? 100.0 * static_cast<double>(step) / static_cast<double>(steps) : 100.0,
                      rate_.per_second(), talus_programs::clock_text(rate_.eta_seconds(steps)).c_str());
        line_.show(b, step == steps);
    }

private:
    talus_programs::progress_line& line_;
    double dt_;
    talus_programs::step_rate rate_;
};

/// The failure in flight as one line on stderr; returns the exit status (2: bad input).
template <class Profile>
int report_failure(std::exception_ptr failure) {
    try {
        std::rethrow_exception(failure);
    } catch (const talus_programs::interrupted& e) {
        std::cerr << said(e.what());
        if (e.checkpoint.empty()) std::cerr << "; nothing to resume\n";
        else
            std::cerr << "; the run is saved in " << e.checkpoint << ": continue it with " << program_name()
                      << " --resume " << e.checkpoint << "\n";
        return e.exit_code();
    } catch (const usage_error& e) {
        std::cerr << said(e.what()) << "\n";
        return 2;
    } catch (const talus::invalid_parameter& e) {
        std::cerr << said(talus_programs::with_flag(e, has_flag<Profile>)) << "\n";
        return 2;
    } catch (const talus::simulation_failure& e) {
        std::cerr << said("simulation failed: ") << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << said("error: ") << e.what() << "\n";
        return 1;
    }
}

/// The run from the bed on; fills `summary`.
template <intruder::intruder_system Simulation>
void run_intruder(const settings& s, intruder::bed& b, std::vector<std::string> time_step_notes,
                  talus_programs::progress_line& progress, nlohmann::json& summary) {
    intruder::check_stroke<intruder::motion_profile_t<Simulation>>(b, s.physics, s.drive);
    intruder::kick_bed_discs(b, static_cast<std::uint64_t>(s.kick_seed), s.kick);  // the ensemble member
    if (s.bed_file)
        time_step_notes = intruder_robust::check_time_step<Simulation>(s.physics, b, s.drive, s.robust.force);
    for (const auto& line : time_step_notes) {
        progress.done();
        std::cerr << said(line) << "\n";  // also with --quiet
    }
    const auto result = intruder_robust::run<Simulation>(s.physics, b, s.drive, s.robust, s.out, s.snapshots,
                                                         s.bed.surface_column, run_progress(progress, s.drive.dt));
    progress.done();
    add_run(summary, result);
}

/// The whole program for the simulation type `Simulation`; returns the exit status. Its intruder
/// motion picks the drive's flags (motion_flags). `program`: the name in messages and in summary.json.
template <intruder::intruder_system Simulation>
int run(int argc, char** argv, const std::string& model_name, const std::string& program = "intruder") {
    using profile = intruder::motion_profile_t<Simulation>;
    static_assert(has_motion_flags<profile>, "the program knows the flags of the motions motion_flags.hpp describes");
    program_name() = program;
    // The copy of an input bed kept with the results; taken back when the input is refused (exit 2),
    // so that bad input leaves no files.
    std::optional<fs::path> bed_copy;
    // Outside the try: an error ends the progress line before it is printed.
    std::optional<talus_programs::progress_line> progress_holder;
    talus_programs::catch_interrupts();
    try {
        const auto parsed = parse<profile>(argc, argv);
        if (!parsed) return 0;
        const settings& s = *parsed;
        auto& progress = progress_holder.emplace(!s.quiet);
        const auto start = std::chrono::steady_clock::now();
        const auto wall = [&] {
            return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        };
        // The time-step check, on the planned bed before a bed is prepared (or reused: a cached bed
        // has the same spec), on the file's bed after loading it. Warnings go out even with --quiet.
        std::vector<std::string> time_step_notes;
        if (s.drive.duration > 0.0 && !s.bed_file)
            time_step_notes = intruder_robust::check_time_step<Simulation>(
                s.physics, talus_programs::planned_bed(s.physics, s.bed), s.drive, s.robust.force);
        auto [b, origin] = obtain_bed<Simulation>(s, progress, bed_copy);
        const auto metrics = intruder::measure(b, s.bed.surface_column * s.physics.mean_diameter);
        nlohmann::json summary = summary_json<profile>(s, model_name, b, metrics, origin);
        if (s.drive.duration > 0.0) run_intruder<Simulation>(s, b, std::move(time_step_notes), progress, summary);
        else summary["status"] = "bed_only";
        write_summary(s.out, summary, wall());
        if (s.drive.duration > 0.0 && s.plots && draw_figures(s.out, s.quiet, progress)) {
            summary["pictures"] = {"rise.png", "snapshots.png"};
            write_summary(s.out, summary, wall());
        }
        if (!s.quiet) say_written(s.out, summary);
        return 0;
    } catch (...) {
        if (progress_holder) progress_holder->done();
        const int status = report_failure<profile>(std::current_exception());
        if (status == 2) {  // bad input leaves no files
            std::error_code ec;
            if (bed_copy) fs::remove(*bed_copy, ec);
            release_claimed_output();
        }
        return status;
    }
}

}  // namespace intruder_app
