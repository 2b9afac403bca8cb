#pragma once
// The two things the program does: the sweep over ranks and threads (or --collect), and --theory.
#include "../common/output_paths.hpp"
#include "beds.hpp"
#include "mpi.hpp"
#include "results_csv.hpp"
#include "scheduler.hpp"
#include "settings.hpp"
#include "sweep_plan.hpp"
#include "theory_json.hpp"
#include "theory_text.hpp"
#include "usage_error.hpp"

#include <cstddef>
#include <iostream>
#include <vector>

namespace phase_diagram {

/// --theory: the model's numbers on stdout (and DIR/theory.json with --out), from rank 0.
inline void print_theory_only(const settings& s, const ranks& world) {
    if (world.rank != 0) return;
    std::vector<intruder::sweep_sample> samples;
    if (s.theory_results) samples = read_sweep_samples(*s.theory_results);
    const auto j = theory_json(s, s.theory_results ? &samples : nullptr);
    print_theory(j, std::cout);
    if (s.theory_out) {
        fs::create_directories(*s.theory_out);
        write_theory_file(*s.theory_out, j);
    }
}

/// DIR and DIR/runs made by rank 0, then the beds; 2 on every rank when a bed is refused.
inline int prepare_sweep(const settings& s, const ranks& world) {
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
    return world.agree(code);
}

/// --collect: results.csv of the finished runs, the rest pending; nothing is run.
inline void collect_finished(const settings& s, const sweep_plan& plan) {
    const std::size_t pending = assemble(s, plan.points, plan.keys, true);
    write_sweep_theory(s, plan.beds[0]);
    if (!s.quiet)
        std::cerr << "phase_diagram: wrote " << (s.out / "results.csv").string() << ": " << plan.points.size() - pending
                  << " of " << plan.points.size() << " runs finished, " << pending << " pending\n";
}

/// This rank's runs; the exit code every rank agrees on. `held_anywhere`: some rank left a run to another process.
inline int run_share(const settings& s, const sweep_plan& plan, const ranks& world, bool& held_anywhere) {
    const rank_share share = share_of_rank(s, plan, world);
    if (!s.quiet && world.rank == 0)
        std::cerr << "phase_diagram: " << plan.points.size() << " runs over " << world.size
                  << " rank(s); rank 0: " << share.skipped << " already finished, " << share.todo.size() << " to do\n";
    if (!s.quiet)
        for (const auto& r : share.redone) std::cerr << "phase_diagram: " << r << "\n";
    const run_outcomes outcomes = run_pool(s, plan, world, share.todo).run();
    for (const auto& e : outcomes.errors) std::cerr << "phase_diagram: error: " << e << "\n";
    if (const int number = talus_programs::pending_signal()) return report_interruption(number, outcomes.stopped);
    if (const int code = world.agree(outcomes.errors.empty() ? 0 : 1); code != 0) return code;
    // Runs another invocation holds: results.csv marks them pending until a rerun finds them done.
    for (const auto& h : outcomes.held)
        std::cerr << "phase_diagram: " << h << "; left to it (pending in results.csv until a rerun finds it done)\n";
    held_anywhere = world.agree(outcomes.held.empty() ? 0 : 1) != 0;
    return 0;
}

inline int sweep(const settings& s, const ranks& world) {
    if (const int code = prepare_sweep(s, world); code != 0) return code;
    const sweep_plan plan = make_plan(s);
    if (s.collect) {
        if (world.rank == 0) collect_finished(s, plan);
        return 0;
    }
    bool held_anywhere = false;
    if (const int code = run_share(s, plan, world, held_anywhere); code != 0) return code;
    if (world.rank == 0) {
        assemble(s, plan.points, plan.keys, held_anywhere);
        const auto j = write_sweep_theory(s, plan.beds[0]);
        if (!s.quiet) {
            std::cerr << "phase_diagram: wrote " << (s.out / "results.csv").string() << "\n";
            print_theory(j, std::cerr);
        }
    }
    return 0;
}

}  // namespace phase_diagram
