#pragma once
// What one invocation is asked to do: the sweep's grid, the bed, the drive, the outputs, --theory.
#include "../common/command_line.hpp"

#include <talus/intruder.hpp>
#include <talus/intruder/cavity.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace phase_diagram {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;

struct settings {
    std::vector<double> amplitudes{0.1, 0.5, 1, 2, 3, 4};
    std::vector<double> frequencies{1, 2.5, 5, 8, 10, 12, 15, 20};
    int seeds = 1;
    std::string integrator = "gear";  ///< gear or verlet-implicit
    std::string contact = "paper";    ///< paper or lammps-granular (the normal law)
    std::string ensemble = "kick";    ///< kick: velocity kick on one bed; beds: one settled bed per seed
    double kick = 0.01;               ///< [m/s]
    intruder::constants physics;
    intruder::bed_spec bed;
    intruder::run_settings drive;     ///< every run's, but for the step with step_per_amplitude
    bool step_per_amplitude = false;  ///< verlet-implicit without --dt: each run at its own |A|'s step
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
    bool force = false;                        ///< run a dt the time-step check refuses
    bool collect = false;                      ///< run nothing: results.csv from the finished runs
    std::vector<std::string> time_step_notes;  ///< the time-step check's warnings (printed by rank 0)
    // --theory
    bool theory = false;
    std::optional<fs::path> theory_results;
    talus::intruder::cavity_parameters cavity;
    double sink_tolerance = 0.0;
    double rise_tolerance = 0.0;
    std::optional<fs::path> theory_out;  ///< --theory with --out: DIR/theory.json
};

/// The step of the runs at amplitude A: verlet-implicit without --dt takes the step of its own
/// |A| (a slower drive takes a longer step), everything else the one --dt.
inline double step_of(const settings& s, double amplitude) {
    return s.step_per_amplitude ? talus_programs::implicit_friction_dt(amplitude) : s.drive.dt;
}

/// The number of beds: one per seed for the beds ensemble, else the one every seed perturbs.
inline int bed_count(const settings& s) {
    return s.ensemble == "beds" ? s.seeds : 1;
}

}  // namespace phase_diagram
