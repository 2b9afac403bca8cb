#pragma once
// The one step loop of a long run: a simulation stepped to a step count in chunks, observers
// (run/concepts.hpp) called at their steps, checkpoints saved and resumed, a stop request honoured,
// progress reported. In the shape of Boost.Odeint's integrate_const(stepper, system, state, t0, t1,
// dt, observer), with the simulation as stepper, system and state:
//
//     talus::run::run_to(sim, steps, options, vtk, dump, my_observer);
//
// Chunks end at every observer's step and every checkpoint step, so the state at each is the same
// whatever else is observed and whether or not the run was interrupted (the steps themselves do
// not depend on the chunking).

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/run/concepts.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>

namespace talus::run {

/// Where a run keeps its state, so that an interrupted run continues instead of starting over.
/// Only for an io::checkpointable_simulation: run_to refuses a checkpoint of any other with one line.
struct checkpoint_options {
    std::filesystem::path file;       ///< saves go here (atomically); empty: no checkpoints, no stop requests
    std::uint64_t every = 0;          ///< save at every multiple of this step count before the last (0: none)
    double every_wall_seconds = 0.0;  ///< and after this much wall time since the last save (0: never)
    bool at_end = false;              ///< and at the last step
    /// Continue from `file` when it holds this run (the same fingerprint); a file of another run,
    /// or one that does not load into this simulation, is ignored and later overwritten.
    bool resume = false;
    bool remove_at_end = false;  ///< remove `file` when the run completes
    std::string fingerprint;     ///< identifies the run's inputs
    std::string prefix = "run";  ///< the runner's records: `<prefix>.fingerprint`, `<prefix>.wall_seconds`
    /// Store the wall time so far, so that a resumed run reports the whole run's. Off, the file is
    /// a function of the state alone (two runs' final checkpoints compare byte for byte).
    bool keep_wall_seconds = true;
    io::checkpoint_extra records;  ///< stored as they are in every checkpoint (observers' records win)
    /// Asked after every chunk before the last step: true saves a checkpoint and throws run::stopped
    /// (a program's signal handler sets what it reads; the run resumes from the file).
    std::function<bool()> stop_requested{};
    /// On a simulation_failure the last good state (the end of the chunk before) is saved here as a
    /// normal checkpoint, so that it can be resumed or inspected; empty: not saved.
    std::filesystem::path failure_file;

    bool enabled() const { return !file.empty(); }
};

/// How run_to runs.
struct options {
    checkpoint_options checkpoint{};
    /// Called with (t, step, last step) at the start and after every chunk.
    std::function<void(double, std::uint64_t, std::uint64_t)> progress{};
    std::uint64_t max_chunk = 1000;         ///< the most steps between two calls of progress or stop_requested
    bool check_health_every_chunk = false;  ///< sim.check_health() after every chunk (a failure: see failure_file)
    /// The program restored the simulation and the observers (run::load_observers) from a
    /// checkpoint itself: the calls at its step were made before it was saved.
    bool resumed = false;
};

/// What run_to reports.
struct report {
    std::uint64_t first_step = 0;  ///< where this part of the run started (0, or where it resumed)
    std::uint64_t last_step = 0;
    double wall_seconds = 0.0;       ///< the whole run's, across resumes (checkpoint_options::keep_wall_seconds)
    double part_wall_seconds = 0.0;  ///< this part's
    /// Steps per wall second of this part (0 when too fast to time).
    double steps_per_second() const {
        return part_wall_seconds > 0.0 ? static_cast<double>(last_step - first_step) / part_wall_seconds : 0.0;
    }
};

/// A run stopped on request (checkpoint_options::stop_requested), its state saved.
struct stopped : std::runtime_error {
    stopped(double t, std::uint64_t step_count, const std::filesystem::path& file)
        : std::runtime_error("stopped at t = " + format_number(t) + " s, step " + std::to_string(step_count) +
                             "; saved in " + file.string()),
          time(t),
          steps(step_count) {}
    double time;
    std::uint64_t steps;
};

/// Adds every observer's state to `extra`.
template <class... Observers>
void save_observers(io::checkpoint_extra& extra, Observers&... observers) {
    [[maybe_unused]] const auto one = [&](auto& o) {
        if constexpr (observer_with_save<std::remove_cvref_t<decltype(o)>>) o.save(extra);
    };
    (one(observers), ...);
}

/// Restores every observer that saves state from `extra` (a checkpoint of the same run); for a
/// program that loads the checkpoint itself (and refuses it in its own words) before run_to.
template <class... Observers>
void load_observers(const io::checkpoint_extra& extra, Observers&... observers) {
    [[maybe_unused]] const auto one = [&](auto& o) {
        if constexpr (observer_with_load<std::remove_cvref_t<decltype(o)>>) o.load(extra);
    };
    (one(observers), ...);
}

/// Runs `sim` (initialized) to step `last_step`, calling every observer at its steps, in the
/// order given, after the step; the checkpoint is saved after them. A fresh run also calls those
/// due at its first step, before stepping; a resumed one had those calls before its save. Throws
/// run::stopped on a stop request and invalid_parameter for a checkpoint the simulation cannot
/// write; a simulation_failure of the steps passes through once the last good state is saved
/// (failure_file) and the observers' `failed` hooks have run.
template <class Simulation, class... Observers>
report run_to(Simulation& sim, std::uint64_t last_step, const options& opt, Observers&&... observers) {
    constexpr bool valid = (detail::check_observer<std::remove_cvref_t<Observers>, Simulation>() && ...);
    if constexpr (!valid) {
        return {};
    } else {
        using clock = std::chrono::steady_clock;
        const checkpoint_options& ck = opt.checkpoint;
        constexpr bool checkpointable = io::checkpointable_simulation<Simulation>;
        if constexpr (!checkpointable) {
            if (ck.enabled() || !ck.failure_file.empty())
                throw invalid_parameter("checkpoint",
                                        "the run's integrator (" + std::string(Simulation::integrator_type::name()) +
                                            ") or driver has no checkpoint support (io::checkpointable_simulation)");
        }
        if (opt.max_chunk == 0) throw invalid_parameter("max chunk", "must be at least 1 step");
        const std::array<schedule, sizeof...(Observers)> schedules{schedule(observers.when())...};

        double earlier_wall = 0.0;  // the interrupted parts' wall time
        bool resumed = opt.resumed;
        if constexpr (checkpointable) {
            std::error_code ec;
            if (ck.enabled() && ck.resume && std::filesystem::exists(ck.file, ec)) {
                Simulation restored = sim;
                std::optional<io::checkpoint_extra> extra;
                try {
                    extra = io::load_checkpoint(restored, ck.file);
                    if (extra->get_string(ck.prefix + ".fingerprint") != ck.fingerprint) extra.reset();
                    else if (ck.keep_wall_seconds) earlier_wall = extra->get<double>(ck.prefix + ".wall_seconds");
                } catch (const std::exception&) {
                    extra.reset();  // a foreign or damaged file: start afresh
                    earlier_wall = 0.0;
                }
                if (extra) {
                    try {
                        load_observers(*extra, observers...);
                    } catch (const std::exception& e) {
                        throw invalid_parameter(ck.file.string(), e.what());
                    }
                    sim = std::move(restored);
                    resumed = true;
                }
            }
        }

        const std::uint64_t first_step = sim.step_count();
        const auto wall_start = clock::now();
        auto last_save = wall_start;
        const auto wall_so_far = [&] {
            return earlier_wall + std::chrono::duration<double>(clock::now() - wall_start).count();
        };
        const auto save = [&](const std::filesystem::path& file, const Simulation& state) {
            if constexpr (checkpointable) {
                io::checkpoint_extra extra = ck.records;
                extra.put(ck.prefix + ".fingerprint", ck.fingerprint);
                if (ck.keep_wall_seconds) extra.put(ck.prefix + ".wall_seconds", wall_so_far());
                save_observers(extra, observers...);
                io::save_checkpoint(state, file, extra);
            }
        };
        // Calls the observers due at `step`; `chunk_end` also those that run after every chunk.
        const auto observe = [&](std::uint64_t step, bool chunk_end) {
            std::size_t k = 0;
            [[maybe_unused]] const auto one = [&](auto& o) {
                const schedule& s = schedules[k++];
                if (s.contains(step, last_step) || (chunk_end && s.every_chunk)) o(std::as_const(sim));
            };
            (one(observers), ...);
        };
        const auto progress = [&] {
            if (opt.progress) opt.progress(sim.time(), sim.step_count(), last_step);
        };

        [[maybe_unused]] const auto one_start = [&](auto& o) {
            if constexpr (observer_with_start<std::remove_cvref_t<decltype(o)>, Simulation>)
                o.start(std::as_const(sim));
        };
        (one_start(observers), ...);
        if (!resumed) observe(first_step, false);
        progress();

        // The last good state is kept only where a failure has a use for it (a copy per chunk).
        constexpr bool failure_hooks = (observer_with_failure<std::remove_cvref_t<Observers>, Simulation> || ...);
        std::optional<Simulation> last_good;
        if (failure_hooks || !ck.failure_file.empty()) last_good.emplace(sim);

        while (sim.step_count() < last_step) {
            const std::uint64_t done = sim.step_count();
            std::uint64_t next = std::min(last_step, done + std::min(opt.max_chunk, last_step - done));
            for (const schedule& s : schedules) next = std::min(next, s.next_after(done, last_step));
            if (ck.enabled() && ck.every) next = std::min(next, (done / ck.every + 1) * ck.every);
            try {
                sim.run(next - done);
                if (opt.check_health_every_chunk) sim.check_health();
            } catch (const simulation_failure&) {
                if (last_good) {
                    if (!ck.failure_file.empty()) save(ck.failure_file, *last_good);
                    [[maybe_unused]] const auto one_failed = [&](auto& o) {
                        if constexpr (observer_with_failure<std::remove_cvref_t<decltype(o)>, Simulation>)
                            o.failed(std::as_const(*last_good));
                    };
                    (one_failed(observers), ...);
                }
                throw;
            }
            observe(next, true);
            bool saved = false;
            if (ck.enabled() &&
                ((ck.every && next % ck.every == 0 && next < last_step) || (ck.at_end && next == last_step))) {
                save(ck.file, sim);
                saved = true;
                last_save = clock::now();
            }
            if (last_good) *last_good = sim;
            progress();
            if (ck.enabled() && next < last_step) {
                if (ck.stop_requested && ck.stop_requested()) {
                    if (!saved) save(ck.file, sim);
                    throw stopped(sim.time(), next, ck.file);
                }
                if (ck.every_wall_seconds > 0.0 &&
                    std::chrono::duration<double>(clock::now() - last_save).count() >= ck.every_wall_seconds) {
                    save(ck.file, sim);
                    last_save = clock::now();
                }
            }
        }

        [[maybe_unused]] const auto one_finish = [&](auto& o) {
            if constexpr (observer_with_finish<std::remove_cvref_t<decltype(o)>, Simulation>)
                o.finish(std::as_const(sim));
        };
        (one_finish(observers), ...);
        if (ck.enabled() && ck.remove_at_end) {
            std::error_code ec;
            std::filesystem::remove(ck.file, ec);
        }
        report r;
        r.first_step = first_step;
        r.last_step = sim.step_count();
        r.part_wall_seconds = std::chrono::duration<double>(clock::now() - wall_start).count();
        r.wall_seconds = earlier_wall + r.part_wall_seconds;
        return r;
    }
}

}  // namespace talus::run
