#pragma once
/// \file
/// Neighbour-search concept.
///
/// ## NeighborSearch
/// Produces the candidate contact pairs: every (i, j), i < j, whose surfaces are closer than
/// the skin, sorted by i then j. Between builds the list stays valid while no particle has moved
/// more than half the skin.
/// Associated types: none beyond `neighbor::index_pair`.
/// Valid expressions (`n` a search object, `p` a `particle_set<space<2>>`, `axes` a `periodic_axes`)
/// - `n.build(p, axes)`                 rebuilds the list for the current positions.
/// - `n.needs_rebuild(p, axes)` -> bool true when some particle moved more than skin / 2
///                                      (or the particle count changed) since the last build.
/// - `n.pairs()` -> `std::span<const index_pair>`
/// - `n.skin()` -> double               [m]
/// Models: `verlet_list` (linked cells, large particles handled apart), `brute_force`.

#include <talus/core/particles.hpp>
#include <talus/core/periodic.hpp>

#include <concepts>
#include <cstdint>
#include <span>

namespace talus::neighbor {

struct index_pair {
    std::uint32_t i;
    std::uint32_t j;
    friend bool operator==(const index_pair&, const index_pair&) = default;
    friend auto operator<=>(const index_pair&, const index_pair&) = default;
};

template <class N>
concept neighbor_search = requires(N& n, const N& cn, const particle_set<space<2>>& p, const periodic_axes& axes) {
    n.build(p, axes);
    { n.needs_rebuild(p, axes) } -> std::convertible_to<bool>;
    { cn.pairs() } -> std::convertible_to<std::span<const index_pair>>;
    { cn.skin() } -> std::convertible_to<double>;
};

}  // namespace talus::neighbor
