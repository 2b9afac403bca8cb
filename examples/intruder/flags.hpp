#pragma once
// The command line: the flags, parsed and checked, a preset filling in what is not given. Touches
// no file (the output directory is output_dir.hpp's).

#include "motion_flags.hpp"
#include "presets.hpp"
#include "program.hpp"
#include "settings.hpp"

#include "../common/command_line.hpp"  // one-line refusals, --version, --integrator
#include "robust_flags.hpp"            // the robustness flags

#include <talus/io/number_format.hpp>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace intruder_app {

/// The flags' values as given, before a preset fills in the others.
template <class Profile>
struct command_line {
    std::string preset_name = "demo";
    long long particles = 0;
    double width = 0, depth = 0, duration = 0, dt = 0, sample_every = 0, intruder_x = 0;
    double young_modulus = 0, intruder_young_modulus = 0, intruder_mass = 0;
    std::string seed = "1";
    int threads = 1, snapshots = 0;
    std::string bed_file, save_bed, out = program_name() + "-out";
    bool no_plots = false, show_config = false;
    typename motion_flags<Profile>::values motion;
    CLI::Option *duration_option, *dt_option, *particles_option, *width_option, *depth_option, *seed_option,
        *intruder_x_option, *bed_option, *save_bed_option, *sample_option, *snapshots_option, *young_modulus_option,
        *intruder_young_modulus_option, *intruder_mass_option;
};

/// Every flag, in --help's order; the motion's own after --preset.
template <class Profile>
void add_flags(CLI::App& app, command_line<Profile>& c, settings& s) {
    using motion = motion_flags<Profile>;
    app.add_option("--preset", c.preset_name, motion::preset_help);
    motion::add(app, c.motion);
    c.duration_option = app.add_option("--duration", c.duration, motion::duration_help);
    c.dt_option = app.add_option(
        "--dt", c.dt,
        "time step [s] (demo 5e-7; paper 1e-6, the paper's; verlet-implicit: 2e-5 up to 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above)");
    app.add_option("--integrator", s.integrator, talus_programs::integrator_help)
        ->check(CLI::IsMember(talus_programs::integrator_names))
        ->capture_default_str();
    c.particles_option = app.add_option("--particles", c.particles, "bed discs (demo 560, paper 20000)");
    c.width_option = app.add_option("--width", c.width, "container width in mean diameters d (demo 30, paper 200)");
    c.depth_option =
        app.add_option("--depth", c.depth, "intruder centre below the free surface, in d (demo 11, paper 37)");
    c.seed_option =
        app.add_option("--bed-seed", c.seed, "random seed of the bed preparation (unsigned integer, default 1)");
    c.intruder_x_option = app.add_option("--intruder-x", c.intruder_x, motion::intruder_x_help);
    c.intruder_mass_option = app.add_option(
        "--intruder-mass", c.intruder_mass,
        "the intruder's mass [kg], its diameter kept (default 0.1131, the paper's hollow glass); the bed is prepared with it");
    c.young_modulus_option = app.add_option(
        "--young-modulus", c.young_modulus,
        "E of the bed discs and the walls (and of the intruder unless --intruder-young-modulus) [Pa] (default 5e6, the paper's); a --bed must have been settled at it");
    c.intruder_young_modulus_option = app.add_option(
        "--intruder-young-modulus", c.intruder_young_modulus,
        "E of the intruder alone [Pa] (default: --young-modulus); its contacts take Hertz's E* of the two; a --bed must have been settled at it");
    app.add_option(
        "--kick-seed", s.kick_seed,
        "ensemble member k: k >= 1 adds to every bed disc a velocity uniform in a disc of radius --kick, drawn from seed k (default 0: the bed as settled)");
    app.add_option("--kick", s.kick, "velocity kick of --kick-seed [m/s] (default 0.01)");
    c.bed_option = app.add_option(
        "--bed", c.bed_file,
        "start from a saved bed (LAMMPS data file; default: prepare one, or reuse OUT/bed.data when its parameters match)");
    c.save_bed_option = app.add_option("--save-bed", c.save_bed,
                                       "also save the prepared bed to this file (default: only OUT/bed.data)");
    app.add_option("--out", c.out, "output directory (default " + c.out + ")");
    app.add_option("--threads", c.threads, "worker threads (default 1; results do not depend on it)");
    c.sample_option = app.add_option("--sample-every", c.sample_every,
                                     "simulated time between trajectory samples [s] (preset: 1e-3)");
    c.snapshots_option = app.add_option("--snapshots", c.snapshots,
                                        "bed snapshots for the pictures, evenly spaced in time (demo 6, paper 8)");
    app.add_flag("--quiet", s.quiet, "no progress line");
    app.add_flag("--no-plots", c.no_plots, "do not call the plotting script");
    app.add_flag("--print-config", c.show_config,
                 "print the resolved parameters as key=value lines and exit 0 (runs nothing, writes nothing)");
    intruder_robust::add_options(app, s.robust);
    talus_programs::add_version_flag(app, program_name());
}

/// Whether the program has `flag` (a library refusal is spelled with it only then).
template <class Profile>
bool has_flag(const std::string& flag) {
    CLI::App app;
    command_line<Profile> c;
    settings s;
    add_flags(app, c, s);
    return app.get_option_no_throw(flag) != nullptr;
}

/// The bed's flags; a bed file excludes the flags that make a bed.
template <class Profile>
void resolve_bed(const command_line<Profile>& c, const preset& p, settings& s) {
    if (given(c.bed_option)) {
        for (const auto* o : {c.particles_option, c.width_option, c.depth_option, c.seed_option, c.intruder_x_option})
            if (given(o))
                throw usage_error(o->get_name(), "the bed file fixes the bed; drop " + o->get_name() + " or --bed");
        s.bed_file = fs::path(c.bed_file);
        std::error_code ec;
        if (!fs::is_regular_file(*s.bed_file, ec) || !std::ifstream(*s.bed_file))
            throw usage_error("--bed", "cannot read '" + c.bed_file + "'");
    }
    if (given(c.particles_option)) talus::require_integer_in_range("--particles", c.particles, 1, 50'000'000);
    s.bed.particles = given(c.particles_option) ? static_cast<std::size_t>(c.particles) : p.particles;
    s.bed.width = given(c.width_option) ? c.width : p.width;
    s.bed.depth = given(c.depth_option) ? c.depth : p.depth;
    if (!talus::io::parse_integer(c.seed, s.bed.seed))
        throw usage_error("--bed-seed",
                          "must be an integer in 0.." + std::to_string(UINT64_MAX) + ", got '" + c.seed + "'");
    // A preset's intruder position belongs to its own bed size.
    s.bed.intruder_x = given(c.intruder_x_option) ? c.intruder_x : given(c.width_option) ? -1.0 : p.intruder_x;
    talus::require_positive("--width", s.bed.width);
    const double narrowest = 3.0 + s.physics.intruder_diameter / s.physics.mean_diameter;
    if (s.bed.width < narrowest)
        throw usage_error("--width", "must be at least " + talus::io::format_number(narrowest) +
                                         " d to hold the intruder and a disc beside it, got " +
                                         talus::io::format_number(s.bed.width));
    talus::require_positive("--depth", s.bed.depth);
    if (given(c.intruder_x_option)) talus::require_non_negative("--intruder-x", c.intruder_x);
}

/// The bodies' flags: the elastic moduli, the intruder's mass (a bed file fixes it), the ensemble kick.
template <class Profile>
void resolve_bodies(const command_line<Profile>& c, settings& s) {
    if (given(c.young_modulus_option)) {
        talus::require_positive("--young-modulus", c.young_modulus);
        s.physics.young_modulus = c.young_modulus;
    }
    if (given(c.intruder_young_modulus_option)) {
        talus::require_positive("--intruder-young-modulus", c.intruder_young_modulus);
        s.physics.intruder_young_modulus = c.intruder_young_modulus;
    }
    if (given(c.intruder_mass_option)) {
        if (given(c.bed_option))
            throw usage_error("--intruder-mass",
                              "the bed file fixes the intruder's mass; drop --intruder-mass or --bed");
        talus::require_positive("--intruder-mass", c.intruder_mass);
        s.physics.intruder_density = c.intruder_mass / s.physics.body.mass(s.physics.intruder_radius(), 1.0);
    }
    talus::require_integer_in_range("--kick-seed", s.kick_seed, 0, 1'000'000'000);
    talus::require_non_negative("--kick", s.kick);
}

/// The drive's flags: the preset's motion, the given flags over it, the step, the sampling.
template <class Profile>
void resolve_drive(const command_line<Profile>& c, const preset& p, settings& s) {
    auto& drive = s.drive;
    drive.amplitude = p.amplitude;
    drive.frequency = p.frequency;
    drive.speed = p.speed;
    drive.ramp_time = p.ramp_time;
    motion_flags<Profile>::resolve(c.motion, drive);
    drive.duration = given(c.duration_option) ? c.duration : p.duration;
    drive.dt = given(c.dt_option) ? c.dt
               : s.integrator == "verlet-implicit"
                   ? talus_programs::implicit_friction_dt(intruder::intruder_motion<Profile>::peak_speed(drive))
                   : p.dt;
    drive.sample_every = given(c.sample_option) ? c.sample_every : p.sample_every;
    // The motion's own checks (run() names the flag of the field they name).
    intruder::intruder_motion<Profile>::validate(drive);
    talus::require_non_negative("--duration", drive.duration);
    talus::require_positive("--dt", drive.dt);
    // No fixed upper bound: the time-step check against the bed's contact time decides (run()).
    if (drive.duration / drive.dt > 1e12) throw usage_error("--duration", "more than 1e12 steps of --dt");
    talus::require_positive("--sample-every", drive.sample_every);
    if (drive.sample_every < drive.dt * (1.0 - 1e-9))
        throw usage_error("--sample-every", "must not be shorter than --dt");
}

/// Threads, snapshots, pictures, outputs and the robustness flags.
template <class Profile>
void resolve_run(const command_line<Profile>& c, const preset& p, settings& s) {
    talus::require_integer_in_range("--threads", c.threads, 1, 1024);
    s.drive.threads = s.bed.threads = c.threads;
    s.bed.scale_to_young_modulus(
        s.physics.stiffest_pair_modulus());  // stiffer contacts: shorter steps and damping to settle
    // The bed's rest check runs at the smaller of its own step and the run's.
    s.bed.check_dt = std::min(s.bed.check_dt, s.drive.dt);
    s.snapshots = given(c.snapshots_option) ? c.snapshots : p.snapshots;
    talus::require_integer_in_range("--snapshots", s.snapshots, 0, 100);
    s.plots = !c.no_plots;
    intruder_robust::validate(s.robust, s.drive.dt);
    s.show_config = c.show_config;
    s.out = fs::path(c.out);
    if (given(c.save_bed_option)) s.save_bed = fs::path(c.save_bed);
    if (s.robust.resume && s.drive.duration == 0.0)
        throw usage_error("--resume", "--duration 0 leaves nothing to continue");
}

/// CLI11's parse of `args`; false after --help and --version (printed).
inline bool parse_flags(CLI::App& app, std::vector<std::string> args) {
    try {
        std::reverse(args.begin(), args.end());  // CLI11 takes the vector last argument first
        app.parse(args);
    } catch (const CLI::CallForHelp& e) {
        app.exit(e);
        return false;
    } catch (const CLI::CallForVersion& e) {
        app.exit(e);
        return false;
    } catch (const CLI::ParseError& e) {
        throw usage_error("", talus_programs::one_line(e.what()));
    }
    return true;
}

/// Parses and validates `args` (the command line without the program's name); touches no file.
/// Returns nullopt after --help and --version.
template <class Profile>
std::optional<settings> parse_arguments(const std::vector<std::string>& args) {
    settings s;
    command_line<Profile> c;
    CLI::App app{motion_flags<Profile>::description, program_name()};
    add_flags(app, c, s);
    if (!parse_flags(app, args)) return std::nullopt;
    for (const CLI::Option* o : app.get_options())  // a flag has no values
        if (o->count() > 0)
            s.given[o->get_name()] = o->get_expected_max() == 0 ? std::vector<std::string>{} : o->results();
    const auto& presets = motion_flags<Profile>::presets();
    const auto it = presets.find(c.preset_name);
    if (it == presets.end()) throw usage_error("--preset", "unknown preset '" + c.preset_name + "' (demo or paper)");
    s.preset = c.preset_name;
    resolve_bed(c, it->second, s);
    resolve_bodies(c, s);
    resolve_drive(c, it->second, s);
    resolve_run(c, it->second, s);
    return s;
}

}  // namespace intruder_app
