#pragma once
// What the runner (run/runner.hpp) asks of an observer, stated as Boost.Odeint states its
// concepts: associated types, valid expressions, models.

#include <talus/io/checkpoint.hpp>

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <type_traits>
#include <vector>

namespace talus::run {

/// The steps at which an observer is called: a union of the fields below. Step 0 counts as a
/// multiple of `every`, so a fresh run calls the observer before its first step.
struct schedule {
    std::uint64_t every = 0;          ///< at every multiple of this step count (0: none)
    std::vector<std::uint64_t> at{};  ///< and at these steps
    bool at_end = false;              ///< and at the run's last step
    /// And at the end of every chunk of steps (at most run_options::max_chunk apart). It does not
    /// end chunks, so a check that runs this way costs nothing in chunking.
    bool every_chunk = false;

    /// Every n steps and (by default) at the last; n = 0: never.
    static schedule every_n(std::uint64_t n, bool and_at_end = true) { return {n, {}, n != 0 && and_at_end, false}; }
    static schedule at_steps(std::vector<std::uint64_t> steps) { return {0, std::move(steps), false, false}; }
    static schedule after_every_chunk() { return {0, {}, false, true}; }

    /// Whether step `s` (the end of a chunk) of a run ending at `end` is one of them.
    bool contains(std::uint64_t s, std::uint64_t end) const {
        return (every != 0 && s % every == 0) || (at_end && s == end) || std::find(at.begin(), at.end(), s) != at.end();
    }
    /// The first of its steps after `s` that ends a chunk (`end` when none comes before).
    std::uint64_t next_after(std::uint64_t s, std::uint64_t end) const {
        std::uint64_t next = end;
        if (every != 0) next = std::min(next, (s / every + 1) * every);
        for (std::uint64_t a : at)
            if (a > s) next = std::min(next, a);
        return next;
    }
};

/// Observer concept. An observer watches a run at the steps it names; the runner calls it with
/// the simulation between steps, after every step up to that one.
///
/// Associated types: none (an observer may template its call on the simulation type).
///
/// Valid expressions (`o` an observer, `c` a const one, `sim` a const Simulation,
/// `x` an io::checkpoint_extra, `cx` a const one):
/// - `c.when()` -> schedule        its steps; read once, when the run starts
/// - `o(sim)`                      called at each of those steps
/// Optional (the runner calls what is there):
/// - `o.start(sim)`                once, before the run's first step (also after a resume)
/// - `o.finish(sim)`               once, after the run's last step
/// - `o.save(x)`                   puts its own state into a checkpoint (record names like "vtk.times")
/// - `o.load(cx)`                  restores that state from a checkpoint of the same run; reads
///                                 everything before it assigns, so that a throw leaves it as it was
/// - `o.failed(sim)`               the run failed (simulation_failure); `sim` is its last good state
/// `save` and `load` go together.
///
/// Models: run::vtk_series_observer, run::lammps_dump_observer, run::last_good_vtp
/// (run/observers.hpp); intruder::run_experiment's sampling; examples/tutorials/07_observer.cpp.
template <class O, class Simulation>
concept observer = requires(O& o, const O& c, const Simulation& sim) {
    { c.when() } -> std::convertible_to<schedule>;
    o(sim);
};

template <class O, class Simulation>
concept observer_with_start = requires(O& o, const Simulation& sim) { o.start(sim); };
template <class O, class Simulation>
concept observer_with_finish = requires(O& o, const Simulation& sim) { o.finish(sim); };
template <class O>
concept observer_with_save = requires(O& o, io::checkpoint_extra& x) { o.save(x); };
template <class O>
concept observer_with_load = requires(O& o, const io::checkpoint_extra& x) { o.load(x); };
template <class O, class Simulation>
concept observer_with_failure = requires(O& o, const Simulation& sim) { o.failed(sim); };

namespace detail {
/// One short error per broken observer; true when `O` is one.
template <class O, class Simulation>
constexpr bool check_observer() {
    static_assert(
        requires(const O& c) {
            { c.when() } -> std::convertible_to<schedule>;
        }, "talus::run observer: needs `talus::run::schedule when() const` (the steps it is called at)");
    static_assert(
        requires(O& o, const Simulation& sim) { o(sim); },
        "talus::run observer: needs a call operator taking the simulation (`void operator()(const Simulation&)`)");
    static_assert(
        observer_with_save<O> == observer_with_load<O>,
        "talus::run observer: `save(io::checkpoint_extra&)` and `load(const io::checkpoint_extra&)` go together");
    return observer<O, Simulation>;
}
}  // namespace detail

}  // namespace talus::run
