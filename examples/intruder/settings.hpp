#pragma once
// The resolved parameters of a run, and --print-config's listing of them.

#include "motion_flags.hpp"
#include "program.hpp"
#include "robust_flags.hpp"  // intruder_robust::options

#include "../common/openmp_waits.hpp"
#include "../common/run_lock.hpp"

#include <talus/io/number_format.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace intruder_app {

struct settings {
    std::string integrator = "gear";  ///< --integrator (main picks the simulation type with it)
    std::string preset = "demo";
    intruder::constants physics;
    intruder::bed_spec bed;
    intruder::run_settings drive;
    std::optional<fs::path> bed_file, save_bed;
    fs::path out = "intruder-out";
    int snapshots = 6;
    long long kick_seed = 0;  ///< --kick-seed: the ensemble member (0: the bed as settled)
    double kick = 0.01;       ///< --kick [m/s]
    bool quiet = false;
    bool plots = true;
    bool show_config = false;  ///< --print-config
    intruder_robust::options robust;
    std::map<std::string, std::vector<std::string>> given;  ///< the flags on the command line, with their values
    std::shared_ptr<talus_programs::directory_lock> lock;   ///< held on --out while the program runs
};

/// The resolved parameters as key=value lines (--print-config): what a run would use, before any work.
template <class Profile>
void print_config(std::ostream& o, const settings& s) {
    const auto n = [](double v) { return talus::io::format_number(v); };
    const double d = s.physics.mean_diameter;
    o << "preset=" << s.preset << "\n"
      << "particles=" << s.bed.particles << "\n"
      << "width_d=" << n(s.bed.width) << "\n"
      << "depth_d=" << n(s.bed.depth) << "\n"
      << "intruder_x_d=" << (s.bed.intruder_x < 0.0 ? n(0.5 * s.bed.width) : n(s.bed.intruder_x)) << "\n"
      << "seed=" << s.bed.seed << "\n"
      << "kick_seed=" << s.kick_seed << "\n"
      << "kick=" << n(s.kick) << "\n"
      << "bed=" << (s.bed_file ? s.bed_file->string() : std::string()) << "\n"
      << "motion=" << intruder::intruder_motion<Profile>::name << "\n";
    motion_flags<Profile>::print(o, s.drive);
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
      << "intruder_young_modulus=" << n(s.physics.intruder_modulus()) << "\n"
      << "rest_energy=" << n(s.bed.rest_energy) << "\n"
      << "integrator=" << s.integrator << "\n"
      << "checkpoint=" << (s.robust.checkpoint ? s.robust.checkpoint->string() : (s.out / "run.checkpoint").string())
      << "\n"
      << "resume=" << (s.robust.resume ? s.robust.resume->string() : std::string()) << "\n";
}

}  // namespace intruder_app
