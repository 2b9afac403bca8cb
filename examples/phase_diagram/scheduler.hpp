#pragma once
// This rank's runs on --threads workers: each run claimed by its run.lock, skipped when done meanwhile.
#include "../common/interrupt.hpp"
#include "mpi.hpp"
#include "run_claim.hpp"
#include "run_one.hpp"
#include "run_summary.hpp"
#include "settings.hpp"
#include "sweep_plan.hpp"

#include <talus/io/number_format.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace phase_diagram {

/// This rank's share: runs i with i % size == rank, minus those already finished.
struct rank_share {
    std::vector<std::size_t> todo;
    std::size_t skipped = 0;
    std::vector<std::string> redone;  ///< "<run>: why": finished under other settings, run again
};

inline rank_share share_of_rank(const settings& s, const sweep_plan& plan, const ranks& world) {
    rank_share share;
    for (std::size_t i = static_cast<std::size_t>(world.rank); i < plan.points.size();
         i += static_cast<std::size_t>(world.size)) {
        const auto summary = s.out / "runs" / plan.points[i].id / "summary.json";
        if (finished_run(summary, plan.keys[i], true)) {
            ++share.skipped;
            continue;
        }
        share.todo.push_back(i);
        if (const auto other = finished_under_other_key(summary, plan.keys[i])) {
            const double dt = other->value("dt", plan.points[i].dt);
            share.redone.push_back(plan.points[i].id + ": its finished run has other settings" +
                                   (dt != plan.points[i].dt ? " (dt " + talus::io::format_number(dt) + " s, now " +
                                                                  talus::io::format_number(plan.points[i].dt) + " s)"
                                                            : std::string()) +
                                   "; it is run again and replaced");
        }
    }
    return share;
}

/// What became of the runs that did not finish here.
struct run_outcomes {
    std::vector<std::string> errors;   ///< "<run>: <what>"
    std::vector<std::string> held;     ///< left to the process that holds their lock
    std::vector<std::string> stopped;  ///< saved at a signal, "<run> at t = ... s"
};

/// The runs of `todo`, each taken by the next free worker.
class run_pool {
public:
    run_pool(const settings& s, const sweep_plan& plan, const ranks& world, const std::vector<std::size_t>& todo)
        : s_(s), plan_(plan), world_(world), todo_(todo), column_(s.bed.surface_column * s.physics.mean_diameter) {}

    run_outcomes run() {
        std::vector<std::thread> pool;
        const int threads = std::min<int>(s_.threads, static_cast<int>(std::max<std::size_t>(todo_.size(), 1)));
        for (int t = 1; t < threads; ++t) pool.emplace_back([this] { work(); });
        work();
        for (auto& t : pool) t.join();
        return std::move(outcomes_);
    }

private:
    void work() {
        for (;;) {
            if (talus_programs::pending_signal()) return;  // no new run after a signal
            const std::size_t n = next_.fetch_add(1);
            if (n >= todo_.size()) return;
            const run_point& pt = plan_.points[todo_[n]];
            try {
                run_claimed(n, pt);
            } catch (const intruder::run_stopped& e) {
                std::lock_guard lock(output_);
                outcomes_.stopped.push_back(pt.id + " at t = " + format_number(e.time) + " s");
            } catch (const std::exception& e) {
                std::lock_guard lock(output_);
                outcomes_.errors.push_back(pt.id + ": " + e.what());
            }
        }
    }

    /// Run n of todo, unless another process holds it or has finished it.
    void run_claimed(std::size_t n, const run_point& pt) {
        const std::string& key = plan_.keys[todo_[n]];
        const fs::path dir = s_.out / "runs" / pt.id;
        fs::create_directories(dir);
        std::string holder;
        const auto lock = run_lock::acquire(dir, holder);
        if (!lock) {
            std::lock_guard guard(output_);
            const auto space = holder.find(' ');
            outcomes_.held.push_back(pt.id + " is being run by process " + holder.substr(0, space) + " on " +
                                     (space == std::string::npos ? std::string("?") : holder.substr(space + 1)));
            return;
        }
        // Another invocation may have finished it since this one made its list.
        if (finished_run(dir / "summary.json", key, true)) {
            if (!s_.quiet) {
                std::lock_guard guard(output_);
                std::cerr << "phase_diagram: " << pt.id << " was finished by another invocation meanwhile; skipped\n";
            }
            return;
        }
        const auto j = do_run(s_, pt, plan_.bed_of(pt), key, column_);
        if (!s_.quiet) report_done(n, pt, j);
    }

    void report_done(std::size_t n, const run_point& pt, const nlohmann::json& j) {
        std::lock_guard lock(output_);
        std::fprintf(
            stderr,
            "phase_diagram: rank %d [%zu/%zu] A = %s m/s, f = %s Hz, seed %d: %s, initial rise rate %s m/s (%.0f s, %.0f s elapsed)\n",
            world_.rank, n + 1, todo_.size(), format_number(pt.amplitude).c_str(), format_number(pt.frequency).c_str(),
            pt.seed, j.value("status", std::string()).c_str(), json_number(j, "initial_rise_rate").c_str(),
            j.value("wall_time", 0.0),
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
    }

    const settings& s_;
    const sweep_plan& plan_;
    const ranks& world_;
    const std::vector<std::size_t>& todo_;
    const double column_;  ///< the surface column's width [m]
    const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::atomic<std::size_t> next_{0};
    std::mutex output_;
    run_outcomes outcomes_;
};

/// After a signal: which runs saved their checkpoints. Returns the exit code 128 + signal.
inline int report_interruption(int signal_number, const std::vector<std::string>& stopped) {
    std::string list;
    for (const auto& r : stopped) list += (list.empty() ? "" : ", ") + r;
    std::cerr << "phase_diagram: interrupted by " << talus_programs::interrupted::signal_name(signal_number) << ": "
              << (stopped.empty()
                      ? std::string("no run was in flight")
                      : std::to_string(stopped.size()) + " run(s) in flight saved their checkpoints (" + list + ")")
              << "; run the same command to continue\n";
    return 128 + signal_number;
}

}  // namespace phase_diagram
