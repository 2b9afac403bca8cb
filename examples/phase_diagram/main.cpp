// phase_diagram: the paper's (A, f) sweep of the oscillating intruder, resumable and parallel
// (threads, and MPI ranks when built with MPI), plus the cavity model's numbers (--theory).
// Flags, outputs, the ensemble perturbation and the resume rule: docs/phase_diagram.md.

#include "../common/interrupt.hpp"     // SIGINT, SIGTERM, SIGHUP: runs in flight checkpoint, then exit
#include "../common/openmp_waits.hpp"  // bounded OpenMP spinning for --threads-per-run
#include "early_flags.hpp"
#include "mpi.hpp"
#include "parse_flags.hpp"
#include "sweep.hpp"
#include "usage_error.hpp"

#include <exception>
#include <iostream>

namespace {

using namespace phase_diagram;

/// The parsed command's work; the exit code.
int run_command(int argc, char** argv, const ranks& world) {
    const auto parsed = parse(argc, argv);
    if (!parsed) return 0;  // --help or --version
    const settings& s = *parsed;
    if (s.theory) {
        print_theory_only(s, world);
        return 0;
    }
    if (world.rank == 0)
        for (const auto& line : s.time_step_notes) std::cerr << "phase_diagram: " << line << "\n";  // also with --quiet
    return sweep(s, world);
}

}  // namespace

int main(int argc, char** argv) {
    // Before MPI starts and anything is written: the restart keeps the process (and its rank).
    talus_programs::prefer_bounded_spinning(requested_threads_per_run(argc, argv), argv);
    const ranks world = start_mpi(argc, argv);
    talus_programs::catch_interrupts();
    int code = 0;
    try {
        code = run_command(argc, argv, world);
    } catch (const usage_error& e) {
        if (world.rank == 0) std::cerr << "phase_diagram: " << e.what() << "\n";
        code = 2;
    } catch (const std::exception& e) {
        std::cerr << "phase_diagram: error: " << e.what() << "\n";
        code = 1;
        abort_other_ranks(world);
    }
    finish_mpi();
    return code;
}
