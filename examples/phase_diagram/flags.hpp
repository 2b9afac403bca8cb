#pragma once
// The command line's options and their --help texts, in the order --help lists them.
#include "../common/command_line.hpp"
#include "settings.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace phase_diagram {

/// What the options read before the checks turn it into settings: texts, numbers that only count
/// when given, and the options whose presence matters.
struct flag_inputs {
    std::string amplitudes = "0.1,0.5,1,2,3,4", frequencies = "1,2.5,5,8,10,12,15,20", bed_file, out;
    std::string bed_seed = "1", theory_results, bed_relaxation = "frictionless";
    long long particles = 0;
    double width = 0, depth = 0, intruder_x = -1, bed_settle_time = 0.0, resize_diameter = 0.0;
    CLI::Option *dt = nullptr, *bed = nullptr, *particles_option = nullptr, *width_option = nullptr,
                *depth_option = nullptr, *intruder_x_option = nullptr, *bed_seed_option = nullptr,
                *relaxation = nullptr, *settle_time = nullptr, *depth_tolerance = nullptr, *resettle = nullptr,
                *disc_masses = nullptr, *intruder_diameter = nullptr, *resize = nullptr, *out_option = nullptr;
};

inline bool given(const CLI::Option* o) {
    return o->count() > 0;
}

inline void add_drive_options(CLI::App& app, settings& s, flag_inputs& in) {
    app.add_option("--amplitudes", in.amplitudes, "A values [m/s], comma separated (default 0.1,0.5,1,2,3,4)");
    app.add_option("--frequencies", in.frequencies, "f values [Hz], comma separated (default 1,2.5,5,8,10,12,15,20)");
    app.add_option("--duration", s.drive.duration,
                   "simulated time of each run [s] (default 1.5: the initial-rise window)")
        ->default_val(1.5);
    in.dt =
        app.add_option(
               "--dt", s.drive.dt,
               "time step [s] (default 5e-7 for gear: Gear at the paper's gamma_t is unstable at the paper's "
               "1e-6 in a packing, docs/model.md; verlet-implicit: each run at the step of its own |A|, 2e-5 up to 1 m/s, "
               "1.75e-5 up to 2 m/s, 1e-5 above; a given --dt is every run's)")
            ->default_val(5e-7);
    app.add_option("--integrator", s.integrator, talus_programs::integrator_help)
        ->check(CLI::IsMember(talus_programs::integrator_names))
        ->default_val("gear");
    app.add_option(
           "--contact", s.contact,
           "the normal law: paper (viscoelastic Hertz, a k sqrt(d) damping) or lammps-granular (Hertz with the "
           "constant dashpot --dashpot-damping: the law of tools/lammps-intruder.in, to split a difference from LAMMPS "
           "into law and code; with --integrator verlet-implicit)")
        ->check(CLI::IsMember({"paper", "lammps-granular"}))
        ->default_val("paper");
    app.add_option("--dashpot-damping", s.physics.dashpot_damping,
                   "eta [N s/m] of --contact lammps-granular (default 6.528e-3, tools/lammps-intruder.in's)")
        ->default_val(6.528e-3);
    app.add_option("--sample-every", s.drive.sample_every, "simulated time between trajectory samples [s]")
        ->default_val(1e-3);
    app.add_option("--initial-window", s.drive.initial_window, "the initial rise rate is taken over t <= this [s]")
        ->default_val(1.5);
}

inline void add_bed_options(CLI::App& app, settings& s, flag_inputs& in) {
    in.bed = app.add_option("--bed", in.bed_file,
                            "the settled bed for every run (LAMMPS data file, e.g. from intruder --save-bed)");
    in.particles_option =
        app.add_option("--particles", in.particles, "without --bed: prepare a bed of this many discs (default 20000)");
    in.width_option = app.add_option("--width", in.width, "without --bed: container width in d (default 200)");
    in.depth_option = app.add_option("--depth", in.depth, "without --bed: intruder depth in d (default 37)");
    in.intruder_x_option = app.add_option("--intruder-x", in.intruder_x,
                                          "without --bed: intruder centre from the left wall in d (default: middle)");
    in.bed_seed_option =
        app.add_option("--bed-seed", in.bed_seed, "without --bed: seed of the (first) bed preparation (default 1)");
    in.relaxation =
        app.add_option("--bed-relaxation", in.bed_relaxation,
                       "without --bed: frictionless (the protocol: poured with gamma_t = 0.5 N s/m, relaxed "
                       "without friction) or paper (poured and relaxed with the paper's law, friction and "
                       "gamma_t, stepped by verlet-implicit: a friction-prepared bed; it creeps and does not "
                       "reach the rest criterion without --bed-settle-time, "
                       "docs/figures/science/controls/README.md)")
            ->check(CLI::IsMember({"frictionless", "paper"}))
            ->default_val("frictionless");
    in.settle_time =
        app.add_option("--bed-settle-time", in.bed_settle_time,
                       "with --bed-relaxation paper: each relaxation is this long under the paper's law, "
                       "unquenched, and the bed is taken as it is then, still creeping (no rest criterion; "
                       "its energy is reported) [s]");
    in.depth_tolerance = app.add_option("--depth-tolerance", s.bed.depth_tolerance,
                                        "without --bed: accepted |intruder depth - --depth| in d (default 0.5)");
}

inline void add_ensemble_options(CLI::App& app, settings& s, flag_inputs& in) {
    app.add_option("--seeds", s.seeds,
                   "runs per (A, f): seed 0 is the bed as settled, seeds 1..K-1 perturbed (--ensemble)")
        ->default_val(1);
    app.add_option("--ensemble", s.ensemble,
                   "kick: seed k adds a random velocity (uniform in a disc of radius --kick) to every bed disc; "
                   "beds: seed k uses a bed prepared with bed seed + k (needs no --bed)")
        ->default_val("kick");
    app.add_option("--kick", s.kick, "velocity kick of the kick ensemble [m/s] (default 0.01)")->default_val(0.01);
    app.add_option("--mass-factor", s.mass_factor,
                   "multiply the intruder's mass and moment of inertia (the paper's M -> 2M, 4M, 8M)")
        ->default_val(1.0);
    in.resettle =
        app.add_flag("--resettle", s.resettle,
                     "with --bed: --mass-factor and --disc-masses put into the bed, which is relaxed again and "
                     "checked for rest, so that every run starts at rest (without it, --mass-factor changes the "
                     "intruder at t = 0 in a bed settled for the paper's mass); made once as DIR/bed-resettled.data");
    in.disc_masses =
        app.add_flag("--disc-masses", s.disc_masses,
                     "with --bed: every body a disc of thickness 2d/3 (m = rho pi r^2 t, I = m r^2 / 2) instead of a "
                     "sphere (m = 4/3 rho pi r^3, I = 2/5 m r^2): a disc of diameter d keeps its mass, the intruder's "
                     "falls 6 times, below the mass of the bed it displaces; implies --resettle");
    app.add_flag("--lock-rotation", s.lock_rotation, "the intruder does not rotate (its moment of inertia infinite)");
    app.add_flag("--centred-strokes", s.drive.centred_strokes,
                 "the first half period at half the speed, so that the strokes span [-A/w, A/w] about the intruder's "
                 "start, not [0, 2A/w] (the paper's v_x = A sin w t from rest)");
}

inline void add_material_options(CLI::App& app, settings& s, flag_inputs& in) {
    app.add_option("--young-modulus", s.physics.young_modulus, "E of every body [Pa] (default 5e6, the paper's)")
        ->default_val(5e6);
    app.add_option("--damping-time", s.physics.damping_time,
                   "a of the viscoelastic normal force [s] (default 1.5e-6, the paper's)")
        ->default_val(1.5e-6);
    in.intruder_diameter = app.add_option("--intruder-diameter", s.physics.intruder_diameter,
                                          "D [m] of a prepared bed's intruder (default 0.06)")
                               ->default_val(0.06);
    in.resize = app.add_option(
        "--resize-intruder", in.resize_diameter,
        "with --bed: the bed's intruder at this D [m] and the same mass (the paper's D -> 2D), "
        "the discs it overlaps removed, then settled and checked for rest; made once as DIR/bed-resized.data");
}

inline void add_output_options(CLI::App& app, settings& s, flag_inputs& in) {
    in.out = s.out.string();
    in.out_option =
        app.add_option("--out", in.out,
                       "output directory (default phase-diagram-out; with --theory: writes DIR/theory.json if given)");
    app.add_option("--threads", s.threads, "runs in parallel on this rank (default 1; results do not depend on it)")
        ->default_val(1);
    app.add_option("--threads-per-run", s.threads_per_run,
                   "worker threads of each run and of the bed preparation, for fewer runs than cores "
                   "(default 1; results do not depend on it)")
        ->default_val(1);
    app.add_option("--checkpoint-every", s.checkpoint_every,
                   "simulated time between checkpoints of a run in flight [s]: a killed sweep resumes its runs there "
                   "(default 0.05; 0: none, an interrupted run starts over)")
        ->default_val(0.05);
    app.add_option("--progress-every", s.progress_every,
                   "wall seconds between progress lines of a run in flight (default 60)")
        ->default_val(60.0);
    app.add_flag("--quiet", s.quiet, "no progress lines");
    app.add_flag("--collect", s.collect,
                 "run nothing: write results.csv from this grid's finished runs, the others with status "
                 "'pending' (to look at a sweep in progress)");
    app.add_flag("--force", s.force, "run a --dt that resolves the shortest contact with fewer than 50 steps (warned)");
}

inline void add_theory_options(CLI::App& app, settings& s, flag_inputs& in) {
    app.add_flag("--theory", s.theory, "print the cavity model's f_c, A_min, g_c for --theory-D/-g/-M and exit");
    app.add_option("--theory-D", s.cavity.intruder_diameter, "intruder diameter D [m] (default 0.06)")
        ->default_val(0.06);
    app.add_option("--theory-g", s.cavity.gravity, "gravity g [m/s^2] (default 9.81)")->default_val(9.81);
    app.add_option("--theory-M", s.cavity.intruder_mass, "intruder mass M [kg] (default 0.113)")->default_val(0.113);
    app.add_option("--theory-alpha", s.cavity.alpha, "avalanche factor alpha (default 2)")->default_val(2.0);
    app.add_option("--theory-epsilon", s.cavity.epsilon, "fluidising fraction epsilon (default 0.5)")->default_val(0.5);
    app.add_option("--theory-phi", s.cavity.mobilising_force, "mobilising force phi [N] (default 3)")->default_val(3.0);
    app.add_option(
        "--theory-results", in.theory_results,
        "a results.csv: estimate from its runs g_c (A omega where the initial rise rate turns negative), pooled and at "
        "each amplitude, and the frequency above which each amplitude stops rising");
    app.add_option("--sink-tolerance", s.sink_tolerance,
                   "a run sinks when its initial rise rate < -this [m/s] (default 0)")
        ->default_val(0.0);
    app.add_option("--rise-tolerance", s.rise_tolerance,
                   "a run rises when its initial rise rate > this [m/s] (default 0)")
        ->default_val(0.0);
}

/// Every option, bound to `s` or to `in`.
inline void add_flags(CLI::App& app, settings& s, flag_inputs& in) {
    add_drive_options(app, s, in);
    add_bed_options(app, s, in);
    add_ensemble_options(app, s, in);
    add_material_options(app, s, in);
    add_output_options(app, s, in);
    add_theory_options(app, s, in);
    talus_programs::add_version_flag(app, "phase_diagram");
}

}  // namespace phase_diagram
