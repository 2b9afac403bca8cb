#pragma once
// Reorders particles so that neighbours in space are neighbours in memory: the force loop then
// reads positions and velocities from cache instead of memory. Identity survives in `id`.

#include <talus/core/particles.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace talus {

/// Applies `order` (new slot k holds old particle order[k]) to every array of `p`.
template <class Space>
void permute(particle_set<Space>& p, const std::vector<std::uint32_t>& order) {
    p.for_each_array([&order](auto& a) {
        auto copy = a;
        for (std::size_t k = 0; k < order.size(); ++k) a[k] = copy[order[k]];
    });
}

/// Sorts particles into rows of height `row` (bottom to top), by x within a row, alternating
/// direction row by row (boustrophedon) so consecutive rows join up. Returns the order applied
/// (new slot k holds old particle order[k]). Deterministic: ties keep the old order.
template <class Space>
std::vector<std::uint32_t> sort_spatially(particle_set<Space>& p, double row) {
    std::vector<std::uint32_t> order(p.size());
    std::iota(order.begin(), order.end(), 0u);
    if (p.empty() || !(row > 0.0)) return order;
    double y0 = p.position[0][1];
    for (const auto& x : p.position) y0 = std::min(y0, x[1]);
    std::vector<std::int64_t> band(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        band[i] = static_cast<std::int64_t>(std::floor((p.position[i][1] - y0) / row));
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        if (band[a] != band[b]) return band[a] < band[b];
        const bool reversed = band[a] % 2 != 0;
        return reversed ? p.position[a][0] > p.position[b][0] : p.position[a][0] < p.position[b][0];
    });
    permute(p, order);
    return order;
}

}  // namespace talus
