#pragma once
// The command line read and checked into settings: every refusal a usage_error naming its flag.
#include "../common/command_line.hpp"
#include "../common/output_paths.hpp"
#include "../common/time_step_check.hpp"
#include "bodies.hpp"
#include "flags.hpp"
#include "settings.hpp"
#include "simulations.hpp"
#include "usage_error.hpp"

#include <talus/io/number_format.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace phase_diagram {

inline std::vector<double> parse_list(const std::string& flag, const std::string& text, bool positive) {
    std::vector<double> values;
    std::stringstream in(text);
    std::string item;
    while (std::getline(in, item, ',')) {
        double v = 0.0;
        if (!talus::io::parse_number(item, v) || !std::isfinite(v))
            throw usage_error(flag + ": '" + item + "' is not a finite number");
        if (positive && !(v > 0.0)) throw usage_error(flag + ": values must be positive, got " + item);
        values.push_back(v);
    }
    if (values.empty()) throw usage_error(flag + ": empty list");
    return values;
}

/// --theory: the cavity model's parameters, and --out made before the numbers are printed.
inline void check_theory_flags(settings& s, const flag_inputs& in) {
    try {
        s.cavity.validate();
    } catch (const talus::invalid_parameter& e) {
        throw flag_error(e, true);
    }
    if (given(in.out_option)) {
        s.theory_out = fs::path(in.out);
        talus_programs::prepare_output_directory("out", *s.theory_out);
    }
}

/// The grid, the ensemble, the threads and the drive's numbers.
inline void check_sweep_numbers(settings& s, const flag_inputs& in) {
    s.amplitudes = parse_list("--amplitudes", in.amplitudes, false);
    s.frequencies = parse_list("--frequencies", in.frequencies, true);
    talus::require_integer_in_range("--seeds", s.seeds, 1, 10000);
    if (s.ensemble != "kick" && s.ensemble != "beds")
        throw usage_error("--ensemble: must be kick or beds, got '" + s.ensemble + "'");
    talus::require_non_negative("--kick", s.kick);
    talus::require_positive("--mass-factor", s.mass_factor);
    talus::require_integer_in_range("--threads", s.threads, 1, 1024);
    talus::require_integer_in_range("--threads-per-run", s.threads_per_run, 1, 1024);
    talus::require_non_negative("--checkpoint-every", s.checkpoint_every);
    if (s.contact == "lammps-granular" && s.integrator != "verlet-implicit")
        throw usage_error("--contact: lammps-granular runs with --integrator verlet-implicit only");
    talus::require_non_negative("--dashpot-damping", s.physics.dashpot_damping);
    talus::require_positive("--progress-every", s.progress_every);
    // No fixed upper bound: the time-step check against the bed's contact time decides.
    talus::require_positive("--dt", s.drive.dt);
    talus::require_positive("--duration", s.drive.duration);
    if (s.drive.duration / s.drive.dt > 1e12) throw usage_error("--duration: more than 1e12 steps of --dt");
    if (!(s.drive.sample_every >= s.drive.dt * (1 - 1e-9)) || !std::isfinite(s.drive.sample_every))
        throw usage_error("--sample-every: must be finite and not shorter than --dt");
    talus::require_positive("--initial-window", s.drive.initial_window);
    s.physics.validate();
}

/// --bed and what may go with it: the preparation's flags may not, the bodies' flags need it.
inline void check_given_bed(settings& s, const flag_inputs& in) {
    if (given(in.bed)) {
        for (const auto* o : {in.particles_option, in.width_option, in.depth_option, in.intruder_x_option,
                              in.bed_seed_option, in.depth_tolerance, in.relaxation, in.settle_time})
            if (given(o)) throw usage_error(o->get_name() + ": the bed file fixes the bed; drop it or --bed");
        if (given(in.intruder_diameter))
            throw usage_error("--intruder-diameter: the bed file fixes the intruder; --resize-intruder resizes it");
        if (given(in.resize)) {
            talus::require_positive("--resize-intruder", in.resize_diameter);
            s.resize_diameter = in.resize_diameter;
        }
        if (s.ensemble == "beds") throw usage_error("--ensemble: 'beds' prepares its beds; drop --bed");
        s.bed_file = fs::path(in.bed_file);
        std::error_code ec;
        if (!fs::is_regular_file(*s.bed_file, ec) || !std::ifstream(*s.bed_file))
            throw usage_error("--bed: cannot read '" + in.bed_file + "'");
    }
    if (given(in.resize) && !given(in.bed))
        throw usage_error(
            "--resize-intruder: resizes the intruder of a --bed (a prepared bed takes --intruder-diameter)");
    for (const auto* o : {in.resettle, in.disc_masses}) {
        if (given(o) && !given(in.bed)) throw usage_error(o->get_name() + ": changes the bodies of a --bed");
        if (given(o) && given(in.resize))
            throw usage_error(o->get_name() + ": --resize-intruder settles a bed of its own; give one of the two");
    }
    if (s.disc_masses) s.resettle = true;
}

/// The bed to prepare without --bed.
inline void set_prepared_bed(settings& s, const flag_inputs& in) {
    if (given(in.particles_option)) talus::require_integer_in_range("--particles", in.particles, 1, 50'000'000);
    if (given(in.particles_option)) s.bed.particles = static_cast<std::size_t>(in.particles);
    if (given(in.width_option)) s.bed.width = in.width;
    if (given(in.depth_option)) s.bed.depth = in.depth;
    s.bed.intruder_x = given(in.intruder_x_option) ? in.intruder_x : -1.0;
    s.bed.paper_law_throughout = in.bed_relaxation == "paper";
    if (given(in.settle_time)) {
        talus::require_positive("--bed-settle-time", in.bed_settle_time);
        if (!s.bed.paper_law_throughout)
            throw usage_error("--bed-settle-time: times the relaxation of --bed-relaxation paper");
        s.bed.friction_settle_time = in.bed_settle_time;
    }
    if (!talus::io::parse_integer(in.bed_seed, s.bed.seed))
        throw usage_error("--bed-seed: must be an unsigned integer, got '" + in.bed_seed + "'");
    s.bed.scale_to_young_modulus(
        s.physics.stiffest_pair_modulus());  // stiffer contacts: shorter steps and damping to settle
    s.bed.check_dt = std::min(s.bed.check_dt, s.drive.dt);
    s.bed.validate();
}

/// The time-step check, before any bed is prepared, at the largest amplitude of each step the runs
/// take (one step, or with step_per_amplitude one per class of |A|): on the --bed file's bed, or
/// on the planned bed (its smallest disc d (1 - spread), the intruder, the walls).
inline void check_time_step_of_sweep(settings& s, const flag_inputs& in) {
    s.step_per_amplitude = s.integrator == "verlet-implicit" && !given(in.dt);
    std::map<double, double> largest_amplitude_of_step;
    for (double a : s.amplitudes) {
        double& largest = largest_amplitude_of_step[step_of(s, a)];
        largest = std::max(largest, std::abs(a));
    }
    intruder::bed checked = s.bed_file ? load_given_bed(*s.bed_file) : talus_programs::planned_bed(s.physics, s.bed);
    change_bodies(checked, s);  // as the runs have them: a lighter intruder has shorter contacts
    for (const auto& [dt, amplitude] : largest_amplitude_of_step) {
        const auto notes =
            s.contact == "lammps-granular" ? talus_programs::check_time_step<lammps_law_simulation_type>(
                                                 s.physics, checked, dt, amplitude, s.force)
            : s.integrator == "verlet-implicit"
                ? talus_programs::check_time_step<implicit_simulation_type>(s.physics, checked, dt, amplitude, s.force)
                : talus_programs::check_time_step<simulation_type>(s.physics, checked, dt, amplitude, s.force);
        s.time_step_notes.insert(s.time_step_notes.end(), notes.begin(), notes.end());
    }
}

/// Every drive the sweep runs must be one the step resolves, and a checkpoint at least a step apart.
inline void check_drives(const settings& s) {
    double longest_step = 0.0;
    for (const double a : s.amplitudes) {
        longest_step = std::max(longest_step, step_of(s, a));
        for (const double f : s.frequencies) {
            intruder::run_settings probe = s.drive;
            probe.frequency = f;
            probe.dt = step_of(s, a);
            try {
                intruder::intruder_motion<talus::drive::sinusoid>::validate(probe);
            } catch (const talus::invalid_parameter& e) {
                throw usage_error("--frequencies" + std::string(e.what()).substr(e.parameter().size()));
            }
        }
    }
    if (s.checkpoint_every > 0.0 && s.checkpoint_every < longest_step)
        throw usage_error("--checkpoint-every: " + talus::io::format_number(s.checkpoint_every) +
                          " s is shorter than --dt (" + talus::io::format_number(longest_step) +
                          " s): give at least --dt, or 0 for no checkpoints");
}

/// The library's checks (talus::invalid_parameter) with the parameter spelled as its flag, so
/// every refusal of a number reads alike and names the value.
inline settings check_flags(settings s, const flag_inputs& in) {
    try {
        talus::require_non_negative("--sink-tolerance", s.sink_tolerance);
        talus::require_non_negative("--rise-tolerance", s.rise_tolerance);
        if (s.theory) {
            check_theory_flags(s, in);
            return s;
        }
        check_sweep_numbers(s, in);
        check_given_bed(s, in);
        set_prepared_bed(s, in);
        check_time_step_of_sweep(s, in);
        check_drives(s);
        s.drive.threads = s.threads_per_run;
        s.bed.threads = s.threads_per_run;
        s.out = fs::path(in.out);
        return s;
    } catch (const talus::invalid_parameter& e) {
        throw flag_error(e);
    }
}

/// The settings, or std::nullopt after --help or --version (printed).
inline std::optional<settings> parse(int argc, char** argv) {
    settings s;
    CLI::App app{
        "Sweep of the oscillating intruder over amplitudes A and frequencies f (the seed paper's phase "
        "diagram): one settled bed, many runs, resumable; writes DIR/results.csv and each run's trajectory. "
        "--theory prints the cavity model's f_c, A_min, g_c instead.",
        "phase_diagram"};
    flag_inputs in;
    add_flags(app, s, in);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        app.exit(e);
        return std::nullopt;
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) {  // --version
            app.exit(e);
            return std::nullopt;
        }
        throw usage_error(talus_programs::one_line(e.what()));
    }
    if (!in.theory_results.empty()) s.theory_results = fs::path(in.theory_results);
    return check_flags(std::move(s), in);
}

}  // namespace phase_diagram
