#pragma once
// simulation's run state for checkpoints (io/checkpoint.hpp): the clock and the contact history
// that differs from a fresh one, keyed by particle pair and by wall slot.

#include <talus/engine/simulation.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace talus {

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline auto simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::export_run_state() const -> run_state {
    run_state s{dt_, start_time_, history_time_, steps_, {}, {}, {}, {}, {}};
    if constexpr (has_history) {
        for (std::size_t k = 0; k < contacts_.size(); ++k)
            if (!is_fresh(history_[k])) {
                s.pair_first.push_back(contacts_[k].i);
                s.pair_second.push_back(contacts_[k].j);
                s.pair_history.push_back(history_[k]);
            }
        for (std::size_t k = 0; k < wall_history_.size(); ++k)
            if (!is_fresh(wall_history_[k])) {
                s.wall_slot.push_back(k);
                s.wall_history.push_back(wall_history_[k]);
            }
    }
    return s;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::import_run_state(const run_state& s) {
    if (!initialized_) throw invalid_parameter("run state", "initialize(dt) must be called first");
    if (s.dt != dt_ || s.start_time != start_time_)
        throw invalid_parameter("run state", "dt or start time differs from initialize()");
    const std::size_t n = particles_.size(), slots = n * boundary_.wall_count();
    if (s.pair_first.size() != s.pair_history.size() || s.pair_second.size() != s.pair_history.size() ||
        s.wall_slot.size() != s.wall_history.size())
        throw invalid_parameter("run state", "history keys and values differ in length");
    if (!has_history && (!s.pair_history.empty() || !s.wall_history.empty()))
        throw invalid_parameter("run state", "contact history given for a memoryless contact law");
    for (std::size_t k = 0; k < s.pair_first.size(); ++k) {
        if (s.pair_first[k] >= s.pair_second[k] || s.pair_second[k] >= n)
            throw invalid_parameter("run state", "pair (" + std::to_string(s.pair_first[k]) + ", " +
                                                     std::to_string(s.pair_second[k]) + ") out of range");
        if (k && (s.pair_first[k - 1] > s.pair_first[k] ||
                  (s.pair_first[k - 1] == s.pair_first[k] && s.pair_second[k - 1] >= s.pair_second[k])))
            throw invalid_parameter("run state", "pairs not sorted by (i, j)");
    }
    for (std::size_t k = 0; k < s.wall_slot.size(); ++k)
        if (s.wall_slot[k] >= slots || (k && s.wall_slot[k - 1] >= s.wall_slot[k]))
            throw invalid_parameter("run state", "wall history slot out of range or unsorted");
    steps_ = s.steps;
    time_ = start_time_ + static_cast<double>(steps_) * dt_;
    history_time_ = s.history_time;
    contacts_.clear();
    for (std::size_t k = 0; k < s.pair_first.size(); ++k)  // keys only: the next build merges them
        contacts_.push_back({s.pair_first[k], s.pair_second[k], pair_cache{}});
    if constexpr (has_history) {
        history_ = s.pair_history;
        wall_history_.assign(slots, history_type{});
        for (std::size_t k = 0; k < s.wall_slot.size(); ++k) wall_history_[s.wall_slot[k]] = s.wall_history[k];
    }
    built_ = false;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline bool simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::is_fresh(const history_type& h) {
    const history_type fresh{};
    return std::memcmp(&h, &fresh, sizeof h) == 0;
}

}  // namespace talus
