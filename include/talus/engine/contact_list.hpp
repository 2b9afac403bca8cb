#pragma once
// simulation's candidate contacts: the neighbour list turned into contact entries with their law
// constants, history carried over by pair, and the particles near a wall.

#include <talus/engine/simulation.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace talus {

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline bool simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::needs_rebuild() const {
    if constexpr (requires { neighbors_.needs_rebuild(particles_, axes_, threads_); }) {
        return neighbors_.needs_rebuild(particles_, axes_, threads_);
    } else {
        return neighbors_.needs_rebuild(particles_, axes_);
    }
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline auto simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::make_pair_cache(std::size_t i,
                                                                                                std::size_t j) const
    -> pair_cache {
    const auto& p = particles_;
    const double ri = p.radius[i], rj = p.radius[j];
    const double mi = p.mass[i], mj = p.mass[j];
    const auto a = p.material[i], b = p.material[j];
    return Contact::make_cache({materials_[a], materials_[b], ri * rj / (ri + rj), mi * mj / (mi + mj)},
                               interactions_(a, b));
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::build_wall_caches() {
    const auto w = boundary_.wall_material();
    wall_cache_.resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        const auto m = particles_.material[i];
        wall_cache_[i] = Contact::make_cache({materials_[m], materials_[w], particles_.radius[i], particles_.mass[i]},
                                             interactions_(m, w));
    }
}

// A new candidate list from the neighbour search, history carried over by (i, j), and the
// threads' share of it.
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::rebuild_contacts() {
    neighbors_.build(particles_, axes_);
    const auto pairs = neighbors_.pairs();
    std::vector<contact_entry> fresh;
    fresh.reserve(pairs.size());
    std::vector<history_type> carried;
    if constexpr (has_history) carried.assign(pairs.size(), history_type{});
    std::size_t old = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const auto q = pairs[k];
        fresh.push_back({q.i, q.j, make_pair_cache(q.i, q.j)});
        if constexpr (has_history) {
            // Both lists are sorted by (i, j): merge to carry history over.
            while (old < contacts_.size() &&
                   (contacts_[old].i < q.i || (contacts_[old].i == q.i && contacts_[old].j < q.j)))
                ++old;
            if (old < contacts_.size() && contacts_[old].i == q.i && contacts_[old].j == q.j)
                carried[k] = history_[old];
        }
    }
    contacts_.swap(fresh);
    if constexpr (has_history) {
        history_.swap(carried);
        pending_.assign(contacts_.size(), history_type{});
    }
    find_wall_candidates();
    if (threads_ > 1) {
        if constexpr (packed_kernel)
            partition_.build(std::span<const contact_entry>(contacts_), particles_.size(),
                             std::span<const std::uint32_t>(wall_candidates_), static_cast<std::size_t>(threads_));
        else incidence_.build(std::span<const contact_entry>(contacts_), particles_.size());
    }
    built_ = true;
}

// Particles within a skin of a wall at the last build: only they can touch one before the
// next build (no particle moves more than skin / 2 in between).
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::find_wall_candidates() {
    wall_candidates_.clear();
    const double skin = neighbors_.skin();
    for (std::size_t i = 0; i < particles_.size(); ++i) {
        bool near = false;
        boundary_.for_each_wall_contact(particles_.position[i], particles_.radius[i] + skin,
                                        [&](std::size_t, double, const vector&) { near = true; });
        if (near) wall_candidates_.push_back(static_cast<std::uint32_t>(i));
    }
}

}  // namespace talus
