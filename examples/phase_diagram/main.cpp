// phase_diagram: the paper's (A, f) sweep of the oscillating intruder, resumable and parallel
// (threads, and MPI ranks when built with MPI), plus the cavity model's numbers (--theory).
// Flags, outputs, the ensemble perturbation and the resume rule: docs/phase_diagram.md.

#include <talus/io/atomic_file.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>
#include <talus/intruder.hpp>
#include <talus/intruder/cavity.hpp>

#include "../common/command_line.hpp"  // one-line refusals
#include "../common/interrupt.hpp"     // SIGINT, SIGTERM, SIGHUP: runs in flight checkpoint, then exit
#include "../common/openmp_waits.hpp"   // bounded OpenMP spinning for --threads-per-run
#include "../common/output_paths.hpp"   // --out checked before any work
#include "../common/progress.hpp"         // step rate and ETA of a run in flight
#include "../common/time_step_check.hpp"  // the time-step check, shared with intruder

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#ifdef PHASE_DIAGRAM_MPI
#include <mpi.h>
#endif

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;
using talus::io::format_number;
using simulation_type = intruder::paper_simulation;
using implicit_simulation_type = intruder::implicit_friction_simulation;
// --contact lammps-granular: LAMMPS's form of the law (tools/lammps-intruder.in), verlet-implicit only.
using lammps_law_simulation_type =
    intruder::intruder_simulation<talus::contact::model<talus::contact::hertz_dashpot, talus::contact::viscous_coulomb>,
                            talus::integrate::verlet_implicit_friction>;


/// Bad input: one line naming the flag, exit code 2.
struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The library's "parameter: problem" with the parameter spelled as this program's flag:
/// "young modulus" -> --young-modulus, "intruder x" -> --intruder-x; the cavity model's
/// parameters -> --theory-D, -g, -M, -alpha, -epsilon, -phi.
usage_error flag_error(const talus::invalid_parameter& e, bool theory = false) {
    std::string flag = e.parameter();
    if (theory) {
        static const std::vector<std::pair<std::string, std::string>> names{
            {"intruder_diameter", "D"}, {"gravity", "g"}, {"intruder_mass", "M"}, {"mobilising_force", "phi"}};
        for (const auto& [parameter, name] : names)
            if (flag == parameter) flag = name;
        flag = "--theory-" + flag;
    } else {
        flag = talus_programs::flag_spelling(flag);
    }
    return usage_error(flag + std::string(e.what()).substr(e.parameter().size()));
}

// --- MPI (a no-op without it) -------------------------------------------------------------

struct ranks {
    int rank = 0, size = 1;
    void barrier() const {
#ifdef PHASE_DIAGRAM_MPI
        if (size > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
    }
    /// Every rank's worst exit code (so that all ranks agree to stop).
    int agree(int code) const {
#ifdef PHASE_DIAGRAM_MPI
        if (size > 1) {
            int worst = 0;
            MPI_Allreduce(&code, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
            return worst;
        }
#endif
        return code;
    }
};

// --- settings -------------------------------------------------------------------------------

struct settings {
    std::vector<double> amplitudes{0.1, 0.5, 1, 2, 3, 4};
    std::vector<double> frequencies{1, 2.5, 5, 8, 10, 12, 15, 20};
    int seeds = 1;
    std::string integrator = "gear";  ///< gear or verlet-implicit
    std::string contact = "paper";    ///< paper or lammps-granular (the normal law)
    std::string ensemble = "kick";  ///< kick: velocity kick on one bed; beds: one settled bed per seed
    double kick = 0.01;             ///< [m/s]
    intruder::constants physics;
    intruder::bed_spec bed;
    intruder::run_settings drive;
    std::optional<fs::path> bed_file;
    std::optional<double> resize_diameter;  ///< --resize-intruder: the --bed's intruder at this D, same mass [m]
    double mass_factor = 1.0;
    bool resettle = false;       ///< --resettle: the bodies' changes put into the bed, which settles again
    bool disc_masses = false;    ///< --disc-masses: disc bodies (mass ~ r^2) instead of spheres
    bool lock_rotation = false;  ///< --lock-rotation: the intruder does not rotate
    fs::path out = "phase-diagram-out";
    int threads = 1;
    int threads_per_run = 1;         ///< worker threads of each run and of the bed preparation
    double checkpoint_every = 0.05;  ///< simulated seconds between a run's checkpoints; 0: none
    double progress_every = 60.0;    ///< wall seconds between a run's progress lines
    bool quiet = false;
    bool force = false;                     ///< run a dt the time-step check refuses
    bool collect = false;                   ///< run nothing: results.csv from the finished runs
    std::vector<std::string> time_step_notes;  ///< the time-step check's warnings (printed by rank 0)
    // --theory
    bool theory = false;
    std::optional<fs::path> theory_results;
    talus::intruder::cavity_parameters cavity;
    double sink_tolerance = 0.0;
    double rise_tolerance = 0.0;
    std::optional<fs::path> theory_out;  ///< --theory with --out: DIR/theory.json
};

std::vector<double> parse_list(const std::string& flag, const std::string& text, bool positive) {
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

/// --mass-factor: the intruder's mass and moment of inertia times `factor`, its radius kept.
void scale_intruder_mass(intruder::bed& b, double factor) {
    if (factor == 1.0) return;
    auto& p = b.particles;
    const std::size_t k = b.intruder;
    p.mass[k] *= factor;
    p.inverse_mass[k] /= factor;
    p.inverse_inertia[k] /= factor;
}

/// A bed file the sweep was given (--bed, or a bed made from it), its problems reported as --bed's.
intruder::bed load_given_bed(const fs::path& path) {
    try {
        return intruder::load_bed(path);
    } catch (const talus::invalid_parameter& e) {
        throw usage_error(std::string("--bed: ") + e.what());
    }
}

/// --disc-masses: the disc thickness 2d/3, so that a disc of the mean diameter d keeps its mass.
double disc_thickness(const intruder::constants& ph) { return 2.0 / 3.0 * ph.mean_diameter; }

/// The runs' masses put into a bed settled with the paper's: the mass factor and the disc bodies
/// (what --resettle settles).
void change_masses(intruder::bed& b, const settings& s) {
    scale_intruder_mass(b, s.mass_factor);
    if (s.disc_masses) intruder::use_disc_bodies(b, disc_thickness(s.physics));
}

/// --lock-rotation: the intruder does not turn.
void lock_rotation(intruder::bed& b, const settings& s) {
    if (s.lock_rotation) b.particles.inverse_inertia[b.intruder] = 0.0, b.particles.angular_velocity[b.intruder] = 0.0;
}

/// The runs' bodies in a bed settled with the paper's (the time-step check's bed).
void change_bodies(intruder::bed& b, const settings& s) {
    change_masses(b, s);
    lock_rotation(b, s);
}

/// A run's bodies from its bed file: a resettled bed already has its masses (a file stores masses,
/// not the disc bodies' inertia); any other gets change_bodies.
void bodies_of_run(intruder::bed& b, const settings& s) {
    if (!s.resettle) return change_bodies(b, s);
    if (s.disc_masses) intruder::use_disc_inertias(b);
    lock_rotation(b, s);
}

std::optional<settings> parse(int argc, char** argv) {
    settings s;
    CLI::App app{"Sweep of the oscillating intruder over amplitudes A and frequencies f (the seed paper's phase "
                 "diagram): one settled bed, many runs, resumable; writes DIR/results.csv and each run's trajectory. "
                 "--theory prints the cavity model's f_c, A_min, g_c instead.",
                 "phase_diagram"};
    std::string amplitudes = "0.1,0.5,1,2,3,4", frequencies = "1,2.5,5,8,10,12,15,20", bed_file, out = s.out.string();
    std::string bed_seed = "1", theory_results;
    long long particles = 0;
    double width = 0, depth = 0, intruder_x = -1;
    app.add_option("--amplitudes", amplitudes, "A values [m/s], comma separated (default 0.1,0.5,1,2,3,4)");
    app.add_option("--frequencies", frequencies, "f values [Hz], comma separated (default 1,2.5,5,8,10,12,15,20)");
    app.add_option("--duration", s.drive.duration, "simulated time of each run [s] (default 1.5: the initial-rise window)")
        ->default_val(1.5);
    auto* o_dt = app.add_option("--dt", s.drive.dt,
                                "time step [s] (default 5e-7 for gear: Gear at the paper's gamma_t is unstable at the paper's "
                                "1e-6 in a packing, docs/model.md; verlet-implicit: 2e-5 up to A = 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above)")
                     ->default_val(5e-7);
    app.add_option("--integrator", s.integrator, talus_programs::integrator_help)
        ->check(CLI::IsMember(talus_programs::integrator_names))
        ->default_val("gear");
    app.add_option("--contact", s.contact,
                   "the normal law: paper (viscoelastic Hertz, a k sqrt(d) damping) or lammps-granular (Hertz with the "
                   "constant dashpot --dashpot-damping: the law of tools/lammps-intruder.in, to split a difference from LAMMPS "
                   "into law and code; with --integrator verlet-implicit)")
        ->check(CLI::IsMember({"paper", "lammps-granular"}))
        ->default_val("paper");
    app.add_option("--dashpot-damping", s.physics.dashpot_damping,
                   "eta [N s/m] of --contact lammps-granular (default 6.528e-3, tools/lammps-intruder.in's)")
        ->default_val(6.528e-3);
    app.add_option("--sample-every", s.drive.sample_every, "simulated time between trajectory samples [s]")->default_val(1e-3);
    app.add_option("--initial-window", s.drive.initial_window, "the initial rise rate is taken over t <= this [s]")->default_val(1.5);
    auto* o_bed = app.add_option("--bed", bed_file, "the settled bed for every run (LAMMPS data file, e.g. from intruder --save-bed)");
    auto* o_particles = app.add_option("--particles", particles, "without --bed: prepare a bed of this many discs (default 20000)");
    auto* o_width = app.add_option("--width", width, "without --bed: container width in d (default 200)");
    auto* o_depth = app.add_option("--depth", depth, "without --bed: intruder depth in d (default 37)");
    auto* o_x = app.add_option("--intruder-x", intruder_x, "without --bed: intruder centre from the left wall in d (default: middle)");
    auto* o_bed_seed = app.add_option("--bed-seed", bed_seed, "without --bed: seed of the (first) bed preparation (default 1)");
    std::string bed_relaxation = "frictionless";
    auto* o_relaxation = app.add_option("--bed-relaxation", bed_relaxation,
                                        "without --bed: frictionless (the protocol: poured with gamma_t = 0.5 N s/m, relaxed "
                                        "without friction) or paper (poured and relaxed with the paper's law, friction and "
                                        "gamma_t, stepped by verlet-implicit: a friction-prepared bed; it creeps and does not "
                                        "reach the rest criterion without --bed-settle-time, "
                                        "docs/figures/science/controls/README.md)")
                             ->check(CLI::IsMember({"frictionless", "paper"}))
                             ->default_val("frictionless");
    double bed_settle_time = 0.0;
    auto* o_settle_time = app.add_option("--bed-settle-time", bed_settle_time,
                                         "with --bed-relaxation paper: each relaxation is this long under the paper's law, "
                                         "unquenched, and the bed is taken as it is then, still creeping (no rest criterion; "
                                         "its energy is reported) [s]");
    auto* o_tolerance = app.add_option("--depth-tolerance", s.bed.depth_tolerance,
                                       "without --bed: accepted |intruder depth - --depth| in d (default 0.5)");
    app.add_option("--seeds", s.seeds, "runs per (A, f): seed 0 is the bed as settled, seeds 1..K-1 perturbed (--ensemble)")
        ->default_val(1);
    app.add_option("--ensemble", s.ensemble, "kick: seed k adds a random velocity (uniform in a disc of radius --kick) to every bed disc; "
                                             "beds: seed k uses a bed prepared with bed seed + k (needs no --bed)")
        ->default_val("kick");
    app.add_option("--kick", s.kick, "velocity kick of the kick ensemble [m/s] (default 0.01)")->default_val(0.01);
    app.add_option("--mass-factor", s.mass_factor, "multiply the intruder's mass and moment of inertia (the paper's M -> 2M, 4M, 8M)")
        ->default_val(1.0);
    auto* o_resettle = app.add_flag("--resettle", s.resettle,
                                    "with --bed: --mass-factor and --disc-masses put into the bed, which is relaxed again and "
                                    "checked for rest, so that every run starts at rest (without it, --mass-factor changes the "
                                    "intruder at t = 0 in a bed settled for the paper's mass); made once as DIR/bed-resettled.data");
    auto* o_disc = app.add_flag("--disc-masses", s.disc_masses,
                                "with --bed: every body a disc of thickness 2d/3 (m = rho pi r^2 t, I = m r^2 / 2) instead of a "
                                "sphere (m = 4/3 rho pi r^3, I = 2/5 m r^2): a disc of diameter d keeps its mass, the intruder's "
                                "falls 6 times, below the mass of the bed it displaces; implies --resettle");
    app.add_flag("--lock-rotation", s.lock_rotation, "the intruder does not rotate (its moment of inertia infinite)");
    app.add_flag("--centred-strokes", s.drive.centred_strokes,
                 "the first half period at half the speed, so that the strokes span [-A/w, A/w] about the intruder's "
                 "start, not [0, 2A/w] (the paper's v_x = A sin w t from rest)");
    app.add_option("--young-modulus", s.physics.young_modulus, "E of every body [Pa] (default 5e6, the paper's)")->default_val(5e6);
    app.add_option("--damping-time", s.physics.damping_time, "a of the viscoelastic normal force [s] (default 1.5e-6, the paper's)")
        ->default_val(1.5e-6);
    auto* o_diameter = app.add_option("--intruder-diameter", s.physics.intruder_diameter, "D [m] of a prepared bed's intruder (default 0.06)")->default_val(0.06);
    double resize_diameter = 0.0;
    auto* o_resize = app.add_option("--resize-intruder", resize_diameter,
                                    "with --bed: the bed's intruder at this D [m] and the same mass (the paper's D -> 2D), "
                                    "the discs it overlaps removed, then settled and checked for rest; made once as DIR/bed-resized.data");
    auto* o_out = app.add_option("--out", out, "output directory (default phase-diagram-out; with --theory: writes DIR/theory.json if given)");
    app.add_option("--threads", s.threads, "runs in parallel on this rank (default 1; results do not depend on it)")->default_val(1);
    app.add_option("--threads-per-run", s.threads_per_run,
                   "worker threads of each run and of the bed preparation, for fewer runs than cores "
                   "(default 1; results do not depend on it)")
        ->default_val(1);
    app.add_option("--checkpoint-every", s.checkpoint_every,
                   "simulated time between checkpoints of a run in flight [s]: a killed sweep resumes its runs there "
                   "(default 0.05; 0: none, an interrupted run starts over)")
        ->default_val(0.05);
    app.add_option("--progress-every", s.progress_every, "wall seconds between progress lines of a run in flight (default 60)")
        ->default_val(60.0);
    app.add_flag("--quiet", s.quiet, "no progress lines");
    app.add_flag("--collect", s.collect,
                 "run nothing: write results.csv from this grid's finished runs, the others with status "
                 "'pending' (to look at a sweep in progress)");
    app.add_flag("--force", s.force, "run a --dt that resolves the shortest contact with fewer than 50 steps (warned)");
    auto* o_theory = app.add_flag("--theory", s.theory, "print the cavity model's f_c, A_min, g_c for --theory-D/-g/-M and exit");
    app.add_option("--theory-D", s.cavity.intruder_diameter, "intruder diameter D [m] (default 0.06)")->default_val(0.06);
    app.add_option("--theory-g", s.cavity.gravity, "gravity g [m/s^2] (default 9.81)")->default_val(9.81);
    app.add_option("--theory-M", s.cavity.intruder_mass, "intruder mass M [kg] (default 0.113)")->default_val(0.113);
    app.add_option("--theory-alpha", s.cavity.alpha, "avalanche factor alpha (default 2)")->default_val(2.0);
    app.add_option("--theory-epsilon", s.cavity.epsilon, "fluidising fraction epsilon (default 0.5)")->default_val(0.5);
    app.add_option("--theory-phi", s.cavity.mobilising_force, "mobilising force phi [N] (default 3)")->default_val(3.0);
    app.add_option("--theory-results", theory_results,
                   "a results.csv: estimate from its runs g_c (A omega where the initial rise rate turns negative), pooled and at "
                   "each amplitude, and the frequency above which each amplitude stops rising");
    app.add_option("--sink-tolerance", s.sink_tolerance, "a run sinks when its initial rise rate < -this [m/s] (default 0)")->default_val(0.0);
    app.add_option("--rise-tolerance", s.rise_tolerance, "a run rises when its initial rise rate > this [m/s] (default 0)")->default_val(0.0);
    talus_programs::add_version_flag(app, "phase_diagram");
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
    (void)o_theory;
    if (!theory_results.empty()) s.theory_results = fs::path(theory_results);
    // The library's checks (talus::invalid_parameter) with the parameter spelled as its flag, so
    // every refusal of a number reads alike and names the value.
    try {
        talus::require_non_negative("--sink-tolerance", s.sink_tolerance);
        talus::require_non_negative("--rise-tolerance", s.rise_tolerance);
        if (s.theory) {
            try {
                s.cavity.validate();
            } catch (const talus::invalid_parameter& e) {
                throw flag_error(e, true);
            }
            if (o_out->count() > 0) {
                s.theory_out = fs::path(out);
                talus_programs::prepare_output_directory("out", *s.theory_out);  // before the numbers are printed
            }
            return s;
        }
        s.amplitudes = parse_list("--amplitudes", amplitudes, false);
        s.frequencies = parse_list("--frequencies", frequencies, true);
        auto given = [](const CLI::Option* o) { return o->count() > 0; };
        talus::require_integer_in_range("--seeds", s.seeds, 1, 10000);
        if (s.ensemble != "kick" && s.ensemble != "beds") throw usage_error("--ensemble: must be kick or beds, got '" + s.ensemble + "'");
        talus::require_non_negative("--kick", s.kick);
        talus::require_positive("--mass-factor", s.mass_factor);
        talus::require_integer_in_range("--threads", s.threads, 1, 1024);
        talus::require_integer_in_range("--threads-per-run", s.threads_per_run, 1, 1024);
        talus::require_non_negative("--checkpoint-every", s.checkpoint_every);
        if (s.contact == "lammps-granular" && s.integrator != "verlet-implicit")
            throw usage_error("--contact: lammps-granular runs with --integrator verlet-implicit only");
        talus::require_non_negative("--dashpot-damping", s.physics.dashpot_damping);
        talus::require_positive("--progress-every", s.progress_every);
        // No fixed upper bound: the time-step check against the bed's contact time decides (below).
        talus::require_positive("--dt", s.drive.dt);
        talus::require_positive("--duration", s.drive.duration);
        if (s.drive.duration / s.drive.dt > 1e12) throw usage_error("--duration: more than 1e12 steps of --dt");
        if (!(s.drive.sample_every >= s.drive.dt * (1 - 1e-9)) || !std::isfinite(s.drive.sample_every))
            throw usage_error("--sample-every: must be finite and not shorter than --dt");
        talus::require_positive("--initial-window", s.drive.initial_window);
        s.physics.validate();
        if (given(o_bed)) {
            for (const auto* o : {o_particles, o_width, o_depth, o_x, o_bed_seed, o_tolerance, o_relaxation, o_settle_time})
                if (given(o)) throw usage_error(o->get_name() + ": the bed file fixes the bed; drop it or --bed");
            if (given(o_diameter))
                throw usage_error("--intruder-diameter: the bed file fixes the intruder; --resize-intruder resizes it");
            if (given(o_resize)) {
                talus::require_positive("--resize-intruder", resize_diameter);
                s.resize_diameter = resize_diameter;
            }
            if (s.ensemble == "beds") throw usage_error("--ensemble: 'beds' prepares its beds; drop --bed");
            s.bed_file = fs::path(bed_file);
            std::error_code ec;
            if (!fs::is_regular_file(*s.bed_file, ec) || !std::ifstream(*s.bed_file)) throw usage_error("--bed: cannot read '" + bed_file + "'");
        }
        if (given(o_resize) && !given(o_bed))
            throw usage_error("--resize-intruder: resizes the intruder of a --bed (a prepared bed takes --intruder-diameter)");
        for (const auto* o : {o_resettle, o_disc}) {
            if (given(o) && !given(o_bed)) throw usage_error(o->get_name() + ": changes the bodies of a --bed");
            if (given(o) && given(o_resize))
                throw usage_error(o->get_name() + ": --resize-intruder settles a bed of its own; give one of the two");
        }
        if (s.disc_masses) s.resettle = true;
        if (given(o_particles)) talus::require_integer_in_range("--particles", particles, 1, 50'000'000);
        if (given(o_particles)) s.bed.particles = static_cast<std::size_t>(particles);
        if (given(o_width)) s.bed.width = width;
        if (given(o_depth)) s.bed.depth = depth;
        s.bed.intruder_x = given(o_x) ? intruder_x : -1.0;
        s.bed.paper_law_throughout = bed_relaxation == "paper";
        if (given(o_settle_time)) {
            talus::require_positive("--bed-settle-time", bed_settle_time);
            if (!s.bed.paper_law_throughout) throw usage_error("--bed-settle-time: times the relaxation of --bed-relaxation paper");
            s.bed.friction_settle_time = bed_settle_time;
        }
        if (!talus::io::parse_integer(bed_seed, s.bed.seed)) throw usage_error("--bed-seed: must be an unsigned integer, got '" + bed_seed + "'");
        s.bed.scale_to_young_modulus(s.physics.young_modulus);  // a stiffer bed needs shorter steps and damping to settle
        s.bed.check_dt = std::min(s.bed.check_dt, s.drive.dt);
        s.bed.validate();
        // The time-step check at the largest amplitude, before any bed is prepared: on the --bed file's
        // bed, or on the planned bed (its smallest disc d (1 - spread), the intruder, the walls).
        double largest_amplitude = 0.0;
        for (double a : s.amplitudes) largest_amplitude = std::max(largest_amplitude, std::abs(a));
        {
            intruder::bed checked;
            if (s.bed_file) {
                checked = load_given_bed(*s.bed_file);
            } else {
                checked = talus_programs::planned_bed(s.physics, s.bed);
            }
            change_bodies(checked, s);  // as the runs have them: a lighter intruder has shorter contacts
            if (s.integrator == "verlet-implicit" && o_dt->count() == 0)
                s.drive.dt = talus_programs::implicit_friction_dt(largest_amplitude);
            s.time_step_notes =
                s.contact == "lammps-granular"
                    ? talus_programs::check_time_step<lammps_law_simulation_type>(s.physics, checked, s.drive.dt, largest_amplitude, s.force)
                : s.integrator == "verlet-implicit"
                    ? talus_programs::check_time_step<implicit_simulation_type>(s.physics, checked, s.drive.dt, largest_amplitude, s.force)
                    : talus_programs::check_time_step<simulation_type>(s.physics, checked, s.drive.dt, largest_amplitude, s.force);
        }
        for (const double f : s.frequencies) {  // every drive the sweep runs must be one the step resolves
            intruder::run_settings probe = s.drive;
            probe.frequency = f;
            try {
                intruder::intruder_motion<talus::drive::sinusoid>::validate(probe);
            } catch (const talus::invalid_parameter& e) {
                throw usage_error("--frequencies" + std::string(e.what()).substr(e.parameter().size()));
            }
        }
        if (s.checkpoint_every > 0.0 && s.checkpoint_every < s.drive.dt)
            throw usage_error("--checkpoint-every: " + format_number(s.checkpoint_every) + " s is shorter than --dt (" +
                              format_number(s.drive.dt) + " s): give at least --dt, or 0 for no checkpoints");
        s.drive.threads = s.threads_per_run;
        s.bed.threads = s.threads_per_run;
        s.out = fs::path(out);
        return s;
    } catch (const talus::invalid_parameter& e) {
        throw flag_error(e);
    }
}

// --- theory ---------------------------------------------------------------------------------

/// Reads (A, f, initial rise rate) of every run that has a rate from a results.csv.
std::vector<talus::intruder::sweep_sample> read_sweep_samples(const fs::path& results) {
    std::ifstream in(results);
    if (!in) throw usage_error("--theory-results: cannot read '" + results.string() + "'");
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::stringstream h(line);
        std::string c;
        while (std::getline(h, c, ',')) header.push_back(c);
    }
    auto column = [&](const std::string& name) {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        throw usage_error("--theory-results: '" + results.string() + "' has no column " + name);
    };
    const std::size_t c_amp = column("amplitude"), c_freq = column("frequency"), c_rate = column("initial_rise_rate");
    const std::size_t needed = std::max({c_amp, c_freq, c_rate});
    std::vector<talus::intruder::sweep_sample> samples;
    while (std::getline(in, line)) {
        std::vector<std::string> fields;
        std::stringstream f(line);
        std::string v;
        while (std::getline(f, v, ',')) fields.push_back(v);
        double a = 0, freq = 0, rate = 0;
        if (fields.size() > needed && talus::io::parse_number(fields[c_amp], a) && talus::io::parse_number(fields[c_freq], freq) &&
            talus::io::parse_number(fields[c_rate], rate) && std::isfinite(a) && std::isfinite(freq) && std::isfinite(rate))
            samples.push_back({a, freq, rate});
    }
    return samples;
}

nlohmann::json theory_json(const settings& s, const std::vector<talus::intruder::sweep_sample>* samples) {
    namespace cavity = talus::intruder;
    const auto& p = s.cavity;
    nlohmann::json j{{"D", p.intruder_diameter},
                     {"g", p.gravity},
                     {"M", p.intruder_mass},
                     {"alpha", p.alpha},
                     {"epsilon", p.epsilon},
                     {"phi", p.mobilising_force},
                     {"f_c", cavity::critical_frequency(p)},
                     {"A_min", cavity::minimal_amplitude(p)},
                     {"g_c_from_phi_epsilon", cavity::critical_acceleration(p)}};
    if (samples) {
        j["runs_with_a_rate"] = samples->size();
        j["sink_tolerance"] = s.sink_tolerance;
        j["rise_tolerance"] = s.rise_tolerance;
        std::vector<cavity::rise_sample> pooled;
        for (const auto& r : *samples) pooled.push_back({r.acceleration(), r.rise_rate});
        try {
            const auto est = cavity::estimate_critical_acceleration(pooled, s.sink_tolerance);
            j["g_c_from_sweep"] = est.value;
            j["g_c_from_sweep_uncertainty"] = est.uncertainty;
            j["g_c_misclassified_runs"] = est.misclassified;
            j["phi_from_sweep_g_c"] = cavity::mobilising_force_from(est.value, p);
        } catch (const talus::invalid_parameter& e) {
            j["g_c_from_sweep"] = nullptr;
            j["g_c_from_sweep_note"] = e.what();
        }
        auto by_amplitude = [](const std::vector<cavity::amplitude_threshold>& estimates, const char* key) {
            auto rows = nlohmann::json::array();
            for (const auto& t : estimates) {
                nlohmann::json row{{"A", t.amplitude}, {"runs", t.runs}};
                if (t.estimate) {
                    row[key] = t.estimate->value;
                    row["uncertainty"] = t.estimate->uncertainty;
                    row["misclassified_runs"] = t.estimate->misclassified;
                } else {
                    row[key] = nullptr;
                    row["note"] = t.note;
                }
                rows.push_back(std::move(row));
            }
            return rows;
        };
        j["g_c_by_amplitude"] = by_amplitude(cavity::estimate_critical_acceleration_by_amplitude(*samples, s.sink_tolerance), "g_c");
        j["rise_frequency_by_amplitude"] = by_amplitude(cavity::estimate_rise_frequency_by_amplitude(*samples, s.rise_tolerance), "f_rise");
    }
    return j;
}

void print_theory(const nlohmann::json& j, std::ostream& out) {
    auto num = [&](const char* key) { return j.contains(key) && j[key].is_number() ? format_number(j[key].get<double>()) : std::string("-"); };
    out << "cavity model (seed paper, section IV) for D = " << num("D") << " m, g = " << num("g") << " m/s^2, M = " << num("M")
        << " kg, alpha = " << num("alpha") << ", epsilon = " << num("epsilon") << ", phi = " << num("phi") << " N\n";
    out << "  f_c   = (alpha/2) sqrt(g/(2D))  = " << num("f_c") << " Hz   (no rise above)\n";
    out << "  A_min = sqrt(g D / 2)           = " << num("A_min") << " m/s  (no rise below)\n";
    out << "  g_c   = 2 phi / (epsilon M)     = " << num("g_c_from_phi_epsilon") << " m/s^2 (no sinking below A omega = g_c)\n";
    if (j.contains("runs_with_a_rate")) {
        out << "  from " << j["runs_with_a_rate"].get<std::size_t>() << " runs: ";
        if (j["g_c_from_sweep"].is_number())
            out << "g_c = " << num("g_c_from_sweep") << " +- " << num("g_c_from_sweep_uncertainty") << " m/s^2 ("
                << j["g_c_misclassified_runs"].get<int>() << " runs on the wrong side), phi = epsilon M g_c / 2 = "
                << num("phi_from_sweep_g_c") << " N\n";
        else
            out << "no g_c: " << j["g_c_from_sweep_note"].get<std::string>() << "\n";
        auto by_amplitude = [&](const char* table, const char* key, const char* name, const char* unit) {
            for (const auto& row : j[table]) {
                out << "    at A = " << format_number(row["A"].get<double>()) << " m/s (" << row["runs"].get<std::size_t>() << " runs): ";
                if (row[key].is_number())
                    out << name << " = " << format_number(row[key].get<double>()) << " +- "
                        << format_number(row["uncertainty"].get<double>()) << " " << unit << " ("
                        << row["misclassified_runs"].get<int>() << " on the wrong side)\n";
                else
                    out << "no " << name << " (" << row["note"].get<std::string>() << ")\n";
            }
        };
        out << "  sinking boundary at each amplitude:\n";
        by_amplitude("g_c_by_amplitude", "g_c", "g_c", "m/s^2");
        out << "  rising stops above, at each amplitude (cavity model: f_c for every A):\n";
        by_amplitude("rise_frequency_by_amplitude", "f_rise", "f_rise", "Hz");
    }
}

// --- runs -------------------------------------------------------------------------------------

struct run_point {
    double amplitude, frequency;
    int seed;
    std::string id;  ///< directory name under runs/
};

std::string number_tag(double v) {
    std::string t = format_number(v);
    for (auto& c : t)
        if (c == '-') c = 'm';
    return t;
}

std::vector<run_point> make_points(const settings& s) {
    std::vector<run_point> points;
    for (double a : s.amplitudes)
        for (double f : s.frequencies)
            for (int k = 0; k < s.seeds; ++k)
            {
                std::string id = "A";  // appended piecewise: g++ 12 warns (-Wrestrict) on "A" + string&&
                id.append(number_tag(a)).append("_f").append(number_tag(f)).append("_s").append(std::to_string(k));
                points.push_back({a, f, k, id});
            }
    return points;
}

/// FNV-1a of a text, as 16 hex digits.
std::string fingerprint(const std::string& text) {
    return talus::hex16(talus::fnv1a64(text));
}

std::string file_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

/// Everything that determines a run's result except (A, f): a finished run with another key is redone.
std::string run_key(const settings& s, const std::string& bed_fingerprint, int seed) {
    std::ostringstream o;
    o << "v1 bed=" << bed_fingerprint << " seed=" << seed << " ensemble=" << s.ensemble;
    if (s.integrator != "gear") o << " integrator=" << s.integrator;  // gear's keys are those of earlier sweeps
    if (s.contact != "paper") o << " contact=" << s.contact << " eta=" << format_number(s.physics.dashpot_damping);
    if (s.resettle) o << " resettled";  // the bed's fingerprint holds the masses
    if (s.disc_masses) o << " disc_masses";
    if (s.lock_rotation) o << " lock_rotation";
    if (s.drive.centred_strokes) o << " centred_strokes";
    for (double v : {s.kick, s.mass_factor, s.drive.duration, s.drive.dt, s.drive.sample_every, s.drive.initial_window,
                     s.drive.settled_rate, s.drive.wall_margin, s.physics.young_modulus, s.physics.poisson_ratio,
                     s.physics.damping_time, s.physics.tangential_damping, s.physics.friction_bed, s.physics.friction_intruder,
                     s.physics.friction_wall, s.physics.gravity})
        o << ' ' << format_number(v);
    return fingerprint(o.str());
}

/// The ensemble's perturbation of seed k >= 1: every bed disc gets a velocity uniform in a disc of
/// radius `kick`, drawn in particle order from random_source(k) (portable, docs/phase_diagram.md).
void perturb(intruder::bed& b, int seed, double kick) {
    if (seed == 0 || kick == 0.0) return;
    intruder::random_source random(static_cast<std::uint64_t>(seed));
    auto& p = b.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Eigen::Vector2d dv = random.in_disc<Eigen::Vector2d>(kick);
        if (i != b.intruder) p.velocity[i] += dv;
    }
}

/// The columns of results.csv (deterministic: no wall times; those are in timings.csv).
const std::vector<std::string>& result_columns() {
    static const std::vector<std::string> c{"amplitude", "frequency", "seed", "initial_rise_rate", "final_rise", "status",
                                            "A_omega", "initial_rise_rate_fit", "final_rate", "max_rise", "min_rise",
                                            "surface_time", "initial_depth", "final_depth", "particles", "dt", "duration",
                                            "steps", "run"};
    return c;
}

std::string json_number(const nlohmann::json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_number()) return "nan";
    if (j[key].is_number_integer()) return std::to_string(j[key].get<std::int64_t>());
    return format_number(j[key].get<double>());
}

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
                std::fprintf(stderr, "phase_diagram: %s continues from its checkpoint at t = %.6g s\n", pt.id.c_str(), t);
        }
        const auto now = std::chrono::steady_clock::now();
        if (s.quiet || std::chrono::duration<double>(now - last).count() < s.progress_every) return;
        last = now;
        std::fprintf(stderr, "phase_diagram: %s  t = %.4f s  %.1f %%  %.0f steps/s  ETA %s\n", pt.id.c_str(), t,
                     100.0 * static_cast<double>(step) / static_cast<double>(std::max<std::uint64_t>(steps, 1)),
                     rate.per_second(), talus_programs::clock_text(rate.eta_seconds(steps)).c_str());
    }
};

/// One run: perturb, drive, write trajectory.csv then summary.json (the completion mark), atomically.
nlohmann::json do_run(const settings& s, const run_point& pt, const intruder::bed& base, const std::string& key, double column) {
    const fs::path dir = s.out / "runs" / pt.id;  // made by the caller, which holds its run.lock
    intruder::run_settings spec = s.drive;
    spec.amplitude = pt.amplitude;
    spec.frequency = pt.frequency;
    const double a_omega = pt.amplitude * 2.0 * std::numbers::pi * pt.frequency;
    nlohmann::json j{{"key", key}, {"amplitude", pt.amplitude}, {"frequency", pt.frequency}, {"seed", pt.seed},
                     {"A_omega", a_omega}, {"dt", spec.dt}, {"duration", spec.duration}, {"run", pt.id},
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
        j["status"] = "stroke_too_wide";
        j["note"] = e.what();
        j["steps"] = 0;
        j["wall_time"] = 0.0;
        talus::io::write_file_atomically(dir / "summary.json", j.dump(1) + "\n");
        return j;
    }
    perturb(b, pt.seed, s.kick);
    bodies_of_run(b, s);
    if (s.resettle || s.lock_rotation)
        j["bodies"] = {{"resettled", s.resettle}, {"disc_masses", s.disc_masses}, {"lock_rotation", s.lock_rotation},
                       {"intruder_mass", b.particles.mass[b.intruder]}};
    try {
        intruder::run_checkpoint checkpoint;
        if (s.checkpoint_every > 0.0)
            checkpoint = {dir / "run.checkpoint", s.checkpoint_every, key, [] { return talus_programs::pending_signal() != 0; }};
        const auto r =
            s.contact == "lammps-granular"
                ? intruder::run_experiment<lammps_law_simulation_type>(s.physics, b, spec, run_progress{s, pt}, s.bed.surface_column, checkpoint)
            : s.integrator == "verlet-implicit"
                ? intruder::run_experiment<implicit_simulation_type>(s.physics, b, spec, run_progress{s, pt}, s.bed.surface_column, checkpoint)
                : intruder::run_experiment<simulation_type>(s.physics, b, spec, run_progress{s, pt}, s.bed.surface_column, checkpoint);
        std::vector<std::vector<double>> rows;
        rows.reserve(r.samples.size());
        for (const auto& x : r.samples) {
            const auto values = intruder::sample_values(x);
            rows.emplace_back(values.begin(), values.end());
        }
        talus::io::write_csv(dir / "trajectory.csv", intruder::sample_columns(), rows);
        const auto& a = r.analysis;
        j["status"] = std::string(intruder::to_string(a.status));
        j["initial_rise_rate"] = a.initial_rise_rate;
        j["initial_rise_rate_fit"] = a.initial_rise_rate_fit;
        j["final_rise"] = a.final_rise;
        j["final_rate"] = a.final_rate;
        j["max_rise"] = a.max_rise;
        j["min_rise"] = a.min_rise;
        j["surface_time"] = std::isnan(a.surface_time) ? nlohmann::json(nullptr) : nlohmann::json(a.surface_time);
        j["final_depth"] = metrics.depth - a.final_rise;
        j["steps"] = r.steps;
        j["wall_time"] = r.wall_seconds;
        j["particle_steps_per_s"] = r.particle_steps_per_second;
        if (s.integrator == "verlet-implicit") {
            j["friction_sweeps_mean"] = r.friction_sweeps_mean;
            j["friction_sweeps_most"] = r.friction_sweeps_most;
            j["friction_unconverged_steps"] = r.friction_unconverged_steps;
        }
    } catch (const talus::simulation_failure& e) {
        j["status"] = "failed";
        j["note"] = e.what();
        j["steps"] = 0;
        j["wall_time"] = 0.0;
    }
    talus::io::write_file_atomically(dir / "summary.json", j.dump(1) + "\n");
    return j;
}

/// runs/<run>/run.lock holds "<pid> <host>" while a process runs that run, so that two
/// invocations whose grids overlap (two terminals, two queues) never run it twice at once: the
/// second leaves it to the first. A lock whose process is gone (same host: killed, crashed) is
/// taken over. The ranks of one MPI job never share a run and need no lock.
class run_lock {
public:
    /// The lock of `dir`, or std::nullopt and its holder's "<pid> <host>" in `holder`.
    static std::optional<run_lock> acquire(const fs::path& dir, std::string& holder) {
        const fs::path path = dir / "run.lock";
        const std::string me = std::to_string(::getpid()) + " " + host_name();
        for (int attempt = 0; attempt < 2; ++attempt) {
            const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
            if (fd >= 0) {
                const std::string line = me + "\n";
                const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
                ::close(fd);
                if (!written) throw std::runtime_error("cannot write " + path.string());
                return run_lock(path);
            }
            if (errno != EEXIST) throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
            std::ifstream in(path);
            long long pid = 0;
            std::string host;
            in >> pid >> host;
            holder = std::to_string(pid) + " " + host;
            const bool gone = pid > 0 && host == host_name() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
            if (!gone) return std::nullopt;  // alive, on another host, or being written right now
            std::error_code ec;
            fs::remove(path, ec);
        }
        return std::nullopt;
    }
    run_lock(run_lock&& other) noexcept : path_(std::exchange(other.path_, {})) {}
    run_lock& operator=(run_lock&&) = delete;
    ~run_lock() {
        std::error_code ec;
        if (!path_.empty()) fs::remove(path_, ec);
    }

private:
    explicit run_lock(fs::path path) : path_(std::move(path)) {}
    static std::string host_name() {
        char name[256] = {};
        ::gethostname(name, sizeof name - 1);
        return name[0] ? name : "localhost";
    }
    fs::path path_;
};

std::optional<nlohmann::json> finished_run(const fs::path& summary, const std::string& key, bool retry_failed = false) {
    std::ifstream in(summary);
    if (!in) return std::nullopt;
    try {
        auto j = nlohmann::json::parse(in);
        // A failed run is redone by the next invocation (after a fix it may succeed).
        if (j.value("key", std::string()) == key && (retry_failed == false || j.value("status", std::string()) != "failed")) return j;
    } catch (const std::exception&) {
    }
    return std::nullopt;
}

/// results.csv, timings.csv and ensemble.csv (mean and sample standard deviation over seeds).
/// `allow_pending`: a run without a finished summary gets a row with status `pending` and NaNs.
/// Returns the number of pending runs.
std::size_t assemble(const settings& s, const std::vector<run_point>& points, const std::vector<std::string>& keys,
                     bool allow_pending = false) {
    std::ostringstream results, timings, ensemble;
    const auto& cols = result_columns();
    for (std::size_t c = 0; c < cols.size(); ++c) results << (c ? "," : "") << cols[c];
    results << "\n";
    timings << "run,wall_time,steps,particle_steps_per_s\n";
    ensemble << "amplitude,frequency,A_omega,runs,initial_rise_rate_mean,initial_rise_rate_std,final_rise_mean,final_rise_std\n";
    std::vector<double> rates, rises;
    std::size_t pending = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        auto j = finished_run(s.out / "runs" / points[i].id / "summary.json", keys[i]);
        if (!j && allow_pending) {
            ++pending;
            j = nlohmann::json{{"status", "pending"},
                               {"A_omega", points[i].amplitude * 2.0 * std::numbers::pi * points[i].frequency}};
        }
        if (!j) throw std::runtime_error("run " + points[i].id + " has no finished summary.json");
        results << format_number(points[i].amplitude) << ',' << format_number(points[i].frequency) << ',' << points[i].seed << ','
                << json_number(*j, "initial_rise_rate") << ',' << json_number(*j, "final_rise") << ','
                << j->value("status", std::string("unknown"));
        for (const char* c : {"A_omega", "initial_rise_rate_fit", "final_rate", "max_rise", "min_rise", "surface_time",
                              "initial_depth", "final_depth", "particles", "dt", "duration", "steps"})
            results << ',' << json_number(*j, c);
        results << ',' << points[i].id << "\n";
        timings << points[i].id << ',' << json_number(*j, "wall_time") << ',' << json_number(*j, "steps") << ','
                << json_number(*j, "particle_steps_per_s") << "\n";
        const std::string st = j->value("status", std::string());
        if (st != "stroke_too_wide" && st != "failed" && st != "pending") {
            rates.push_back((*j)["initial_rise_rate"].get<double>());
            rises.push_back((*j)["final_rise"].get<double>());
        }
        if (points[i].seed == s.seeds - 1) {  // last seed of this (A, f)
            auto mean_std = [](const std::vector<double>& v) {
                if (v.empty()) return std::pair<double, double>{NAN, NAN};
                double m = 0;
                for (double x : v) m += x;
                m /= static_cast<double>(v.size());
                double q = 0;
                for (double x : v) q += (x - m) * (x - m);
                return std::pair<double, double>{m, v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0};
            };
            const auto [rm, rs] = mean_std(rates);
            const auto [fm, fsd] = mean_std(rises);
            ensemble << format_number(points[i].amplitude) << ',' << format_number(points[i].frequency) << ','
                     << format_number(points[i].amplitude * 2.0 * std::numbers::pi * points[i].frequency) << ',' << rates.size()
                     << ',' << format_number(rm) << ',' << format_number(rs) << ',' << format_number(fm) << ','
                     << format_number(fsd) << "\n";
            rates.clear(), rises.clear();
        }
    }
    talus::io::write_file_atomically(s.out / "results.csv", results.str());
    talus::io::write_file_atomically(s.out / "timings.csv", timings.str());
    talus::io::write_file_atomically(s.out / "ensemble.csv", ensemble.str());
    return pending;
}

/// The bed file of ensemble member `seed` (prepared by rank 0 when missing or stale).
fs::path bed_path(const settings& s, int seed) {
    if (s.bed_file) return s.resize_diameter ? s.out / "bed-resized.data" : s.resettle ? s.out / "bed-resettled.data" : *s.bed_file;
    const std::uint64_t bed_seed = s.bed.seed + (s.ensemble == "beds" ? static_cast<std::uint64_t>(seed) : 0u);
    return s.out / ("bed-seed" + std::to_string(bed_seed) + ".data");
}

std::string bed_title(const settings& s, std::uint64_t seed) {
    std::ostringstream o;
    o << "talus phase_diagram bed particles=" << s.bed.particles << " width_d=" << format_number(s.bed.width)
      << " depth_d=" << format_number(s.bed.depth) << " intruder_x_d=" << format_number(s.bed.intruder_x)
      << " D=" << format_number(s.physics.intruder_diameter) << " E=" << format_number(s.physics.young_modulus)
      << " a=" << format_number(s.physics.damping_time) << " seed=" << seed;
    if (s.bed.paper_law_throughout) o << " relaxation=paper";
    if (s.bed.friction_settle_time > 0.0) o << " settle_time=" << format_number(s.bed.friction_settle_time);
    return o.str();
}

/// The first line of a file ("" when it cannot be read): a bed file's title.
std::string first_line(const fs::path& path) {
    std::string first;
    std::ifstream in(path);
    std::getline(in, first);
    return first;
}

/// A progress line every --progress-every wall seconds while a bed settles (a stiff bed can take an hour).
intruder::settle_observer settle_progress_lines(const settings& s, bool quiet) {
    if (quiet) return {};
    const auto start = std::chrono::steady_clock::now();
    return [&s, start, last = start](const intruder::settle_progress& p) mutable {
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last).count() < s.progress_every) return;
        last = now;
        std::cerr << talus_programs::settle_text("phase_diagram", p.stage, p.time, p.kinetic_energy_per_particle, p.target,
                                                 std::chrono::duration<double>(now - start).count())
                  << '\n';
    };
}

/// DIR/bed-resized.data: the --bed with its intruder at --resize-intruder (made when missing or
/// made from another bed or diameter).
void resize_bed(const settings& s, bool quiet) {
    const fs::path path = bed_path(s, 0);
    const std::string title = "talus phase_diagram resized bed source=" + fingerprint(file_text(*s.bed_file)) +
                              " D=" + format_number(*s.resize_diameter);
    if (first_line(path) == title) return;
    intruder::bed source = load_given_bed(*s.bed_file);
    if (!quiet) std::cerr << "phase_diagram: resizing the intruder of " << s.bed_file->string() << " to D = "
                          << format_number(*s.resize_diameter) << " m -> " << path.string() << "\n";
    const Eigen::Vector2d before = source.particles.position[source.intruder];
    auto [b, report] =
        intruder::resize_intruder<simulation_type>(s.physics, source, 0.5 * *s.resize_diameter, s.bed, settle_progress_lines(s, quiet));
    if (!quiet)
        std::cerr << "phase_diagram: resized in " << format_number(report.wall_seconds) << " s: " << report.moved_discs
                  << " discs removed, the intruder moved "
                  << format_number((b.particles.position[b.intruder] - before).norm() / s.physics.mean_diameter)
                  << " d while settling, depth " << format_number(report.metrics.depth / s.physics.mean_diameter) << " d\n";
    intruder::save_bed(path, b, title);
}

/// DIR/bed-resettled.data: the --bed with the runs' bodies (--mass-factor, --disc-masses), settled
/// again (made when missing or made from another bed or other bodies).
void resettle_bed(const settings& s, bool quiet) {
    const fs::path path = bed_path(s, 0);
    const std::string title = "talus phase_diagram resettled bed source=" + fingerprint(file_text(*s.bed_file)) +
                              " mass_factor=" + format_number(s.mass_factor) + " disc_masses=" + (s.disc_masses ? "1" : "0");
    if (first_line(path) == title) return;
    intruder::bed b = load_given_bed(*s.bed_file);
    if (!quiet) std::cerr << "phase_diagram: settling " << s.bed_file->string() << " again with the runs' bodies -> " << path.string() << "\n";
    const Eigen::Vector2d before = b.particles.position[b.intruder];
    change_masses(b, s);
    const auto report = intruder::resettle<simulation_type>(s.physics, b, s.bed, settle_progress_lines(s, quiet));
    if (!quiet)
        std::cerr << "phase_diagram: settled in " << format_number(report.wall_seconds) << " s: the intruder moved "
                  << format_number((b.particles.position[b.intruder] - before).norm() / s.physics.mean_diameter)
                  << " d, depth " << format_number(report.metrics.depth / s.physics.mean_diameter) << " d\n";
    intruder::save_bed(path, b, title);
}

void prepare_beds(const settings& s, bool quiet) {
    if (s.bed_file) {
        if (s.resize_diameter) resize_bed(s, quiet);
        if (s.resettle) resettle_bed(s, quiet);
        return;
    }
    const int beds = s.ensemble == "beds" ? s.seeds : 1;
    for (int k = 0; k < beds; ++k) {
        intruder::bed_spec spec = s.bed;
        spec.seed = s.bed.seed + static_cast<std::uint64_t>(k);
        const fs::path path = bed_path(s, k);
        const std::string title = bed_title(s, spec.seed);
        if (first_line(path) == title) continue;
        if (!quiet) std::cerr << "phase_diagram: preparing " << path.string() << " (" << spec.particles << " discs)\n";
        auto [b, report] = s.bed.paper_law_throughout  // Gear is unstable at the paper's gamma_t and the pour's step
                               ? intruder::prepare_bed<implicit_simulation_type>(s.physics, spec, settle_progress_lines(s, quiet))
                               : intruder::prepare_bed<simulation_type>(s.physics, spec, settle_progress_lines(s, quiet));
        if (!quiet)
            std::cerr << "phase_diagram: bed ready in " << format_number(report.wall_seconds) << " s: height "
                      << format_number(report.metrics.bed_height / s.physics.mean_diameter) << " d, depth "
                      << format_number(report.metrics.depth / s.physics.mean_diameter) << " d, packing "
                      << format_number(report.metrics.packing_fraction) << ", E/particle "
                      << format_number(report.metrics.kinetic_energy_per_particle) << " J\n";
        intruder::save_bed(path, b, title);
    }
}

/// DIR/theory.json: the cavity model for the paper's D, g and the intruder's actual mass, with
/// g_c estimated from DIR/results.csv.
nlohmann::json write_theory(const settings& s, const intruder::bed& bed) {
    settings t = s;
    t.cavity.intruder_diameter = 2.0 * bed.particles.radius[bed.intruder];
    t.cavity.gravity = s.physics.gravity;
    t.cavity.intruder_mass = bed.particles.mass[bed.intruder] * (s.resettle ? 1.0 : s.mass_factor);
    const auto samples = read_sweep_samples(s.out / "results.csv");
    auto j = theory_json(t, &samples);
    talus::io::write_file_atomically(s.out / "theory.json", j.dump(2) + "\n");
    return j;
}

int sweep(const settings& s, const ranks& world) {
    if (world.rank == 0) {
        try {
            talus_programs::prepare_output_directory("--out", s.out);
            talus_programs::prepare_output_directory("--out", s.out / "runs");
        } catch (const talus::invalid_parameter& e) {
            throw usage_error(e.what());
        }
    }
    world.barrier();
    int code = 0;
    try {
        if (world.rank == 0 && !s.collect) prepare_beds(s, s.quiet);
    } catch (const talus::invalid_parameter& e) {
        std::cerr << "phase_diagram: " << flag_error(e).what() << "\n";
        code = 2;
    }
    if ((code = world.agree(code)) != 0) return code;

    const auto points = make_points(s);
    std::vector<std::string> keys(points.size());
    std::vector<intruder::bed> beds;
    std::vector<std::string> bed_prints;
    for (int k = 0; k < (s.ensemble == "beds" ? s.seeds : 1); ++k) {
        const fs::path path = bed_path(s, k);
        beds.push_back(load_given_bed(path));
        bed_prints.push_back(fingerprint(file_text(path)));
    }
    auto bed_of = [&](int seed) { return s.ensemble == "beds" ? static_cast<std::size_t>(seed) : std::size_t{0}; };
    for (std::size_t i = 0; i < points.size(); ++i) keys[i] = run_key(s, bed_prints[bed_of(points[i].seed)], points[i].seed);

    if (s.collect) {
        if (world.rank != 0) return 0;
        const std::size_t pending = assemble(s, points, keys, true);
        write_theory(s, beds[0]);
        if (!s.quiet)
            std::cerr << "phase_diagram: wrote " << (s.out / "results.csv").string() << ": " << points.size() - pending
                      << " of " << points.size() << " runs finished, " << pending << " pending\n";
        return 0;
    }
    // This rank's share: runs i with i % size == rank, minus those already finished.
    std::vector<std::size_t> todo;
    std::size_t skipped = 0;
    for (std::size_t i = static_cast<std::size_t>(world.rank); i < points.size(); i += static_cast<std::size_t>(world.size)) {
        if (finished_run(s.out / "runs" / points[i].id / "summary.json", keys[i], true)) ++skipped;
        else todo.push_back(i);
    }
    if (!s.quiet && world.rank == 0)
        std::cerr << "phase_diagram: " << points.size() << " runs over " << world.size << " rank(s); rank 0: " << skipped
                  << " already finished, " << todo.size() << " to do\n";
    const double column = s.bed.surface_column * s.physics.mean_diameter;
    std::atomic<std::size_t> next{0};
    std::mutex output;
    std::vector<std::string> errors, held, stopped;
    const auto start = std::chrono::steady_clock::now();
    auto worker = [&] {
        for (;;) {
            if (talus_programs::pending_signal()) return;  // no new run after a signal
            const std::size_t n = next.fetch_add(1);
            if (n >= todo.size()) return;
            const auto& pt = points[todo[n]];
            try {
                const fs::path dir = s.out / "runs" / pt.id;
                fs::create_directories(dir);
                std::string holder;
                const auto lock = run_lock::acquire(dir, holder);
                if (!lock) {
                    std::lock_guard guard(output);
                    const auto space = holder.find(' ');
                    held.push_back(pt.id + " is being run by process " + holder.substr(0, space) + " on " +
                                   (space == std::string::npos ? std::string("?") : holder.substr(space + 1)));
                    continue;
                }
                // Another invocation may have finished it since this one made its list.
                if (finished_run(dir / "summary.json", keys[todo[n]], true)) {
                    if (!s.quiet) {
                        std::lock_guard guard(output);
                        std::cerr << "phase_diagram: " << pt.id << " was finished by another invocation meanwhile; skipped\n";
                    }
                    continue;
                }
                const auto j = do_run(s, pt, beds[bed_of(pt.seed)], keys[todo[n]], column);
                if (!s.quiet) {
                    std::lock_guard lock(output);
                    std::fprintf(stderr, "phase_diagram: rank %d [%zu/%zu] A = %s m/s, f = %s Hz, seed %d: %s, initial rise rate %s m/s (%.0f s, %.0f s elapsed)\n",
                                 world.rank, n + 1, todo.size(), format_number(pt.amplitude).c_str(), format_number(pt.frequency).c_str(),
                                 pt.seed, j.value("status", std::string()).c_str(), json_number(j, "initial_rise_rate").c_str(),
                                 j.value("wall_time", 0.0),
                                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
                }
            } catch (const intruder::run_stopped& e) {
                std::lock_guard lock(output);
                stopped.push_back(pt.id + " at t = " + format_number(e.time) + " s");
            } catch (const std::exception& e) {
                std::lock_guard lock(output);
                errors.push_back(pt.id + ": " + e.what());
            }
        }
    };
    std::vector<std::thread> pool;
    const int threads = std::min<int>(s.threads, static_cast<int>(std::max<std::size_t>(todo.size(), 1)));
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    for (const auto& e : errors) std::cerr << "phase_diagram: error: " << e << "\n";
    if (const int number = talus_programs::pending_signal()) {
        std::string list;
        for (const auto& r : stopped) list += (list.empty() ? "" : ", ") + r;
        std::cerr << "phase_diagram: interrupted by " << talus_programs::interrupted::signal_name(number) << ": "
                  << (stopped.empty() ? std::string("no run was in flight")
                                      : std::to_string(stopped.size()) + " run(s) in flight saved their checkpoints (" + list + ")")
                  << "; run the same command to continue\n";
        return 128 + number;
    }
    if ((code = world.agree(errors.empty() ? 0 : 1)) != 0) return code;
    // Runs another invocation holds: results.csv marks them pending until a rerun finds them done.
    for (const auto& h : held)
        std::cerr << "phase_diagram: " << h << "; left to it (pending in results.csv until a rerun finds it done)\n";
    const int held_anywhere = world.agree(held.empty() ? 0 : 1);

    if (world.rank == 0) {
        assemble(s, points, keys, held_anywhere != 0);
        const auto j = write_theory(s, beds[0]);
        if (!s.quiet) {
            std::cerr << "phase_diagram: wrote " << (s.out / "results.csv").string() << "\n";
            print_theory(j, std::cerr);
        }
    }
    return 0;
}

/// --threads-per-run as given, read before anything else (parse() checks it): 1 when absent or malformed.
int requested_threads_per_run(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const std::string flag = "--threads-per-run";
        std::string value;
        if (a == flag && i + 1 < argc) value = argv[i + 1];
        else if (a.rfind(flag + "=", 0) == 0) value = a.substr(flag.size() + 1);
        else continue;
        char* end = nullptr;
        const long n = std::strtol(value.c_str(), &end, 10);
        return end != value.c_str() && *end == '\0' && n > 1 && n <= 1024 ? static_cast<int>(n) : 1;
    }
    return 1;
}

}  // namespace

int main(int argc, char** argv) {
    // Before MPI starts and anything is written: the restart keeps the process (and its rank).
    talus_programs::prefer_bounded_spinning(requested_threads_per_run(argc, argv), argv);
    ranks world;
#ifdef PHASE_DIAGRAM_MPI
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &world.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &world.size);
#endif
    talus_programs::catch_interrupts();
    int code = 0;
    try {
        const auto parsed = parse(argc, argv);
        if (parsed) {
            const settings& s = *parsed;
            if (s.theory) {
                if (world.rank == 0) {
                    std::vector<talus::intruder::sweep_sample> samples;
                    if (s.theory_results) samples = read_sweep_samples(*s.theory_results);
                    const auto j = theory_json(s, s.theory_results ? &samples : nullptr);
                    print_theory(j, std::cout);
                    if (s.theory_out) {
                        fs::create_directories(*s.theory_out);
                        talus::io::write_file_atomically(*s.theory_out / "theory.json", j.dump(2) + "\n");
                    }
                }
            } else {
                if (world.rank == 0)
                    for (const auto& line : s.time_step_notes) std::cerr << "phase_diagram: " << line << "\n";  // also with --quiet
                code = sweep(s, world);
            }
        }
    } catch (const usage_error& e) {
        if (world.rank == 0) std::cerr << "phase_diagram: " << e.what() << "\n";
        code = 2;
    } catch (const std::exception& e) {
        std::cerr << "phase_diagram: error: " << e.what() << "\n";
        code = 1;
#ifdef PHASE_DIAGRAM_MPI
        if (world.size > 1) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    }
#ifdef PHASE_DIAGRAM_MPI
    MPI_Finalize();
#endif
    return code;
}
