#pragma once
// How several threads share the pair forces without changing a bit: contiguous particle ranges
// with the contacts that cross them (the packed kernel), or each particle's contacts in
// increasing index (the buffered gather of the other kernels). docs/architecture.md,
// "Determinism and threads".

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace talus::engine {

/// The particles cut into contiguous ranges, one per thread, with about equal work. A range's
/// thread resets its particles' forces, adds the shares of the contacts that reach into it from
/// earlier ranges (`incoming`: j here, i before, in increasing index), scatters its own contacts
/// (i here) and adds its wall candidates; so every particle sums its terms in increasing contact
/// index, the order of the one-thread scatter. Bounds per range r are [x[r], x[r + 1]).
struct thread_partition {
    std::vector<std::uint32_t> particle;        ///< particle bounds (ranges + 1)
    std::vector<std::uint32_t> contact;         ///< bounds of the contacts whose i is in the range
    std::vector<std::uint32_t> wall;            ///< bounds in the wall candidates
    std::vector<std::uint32_t> incoming_start;  ///< bounds in `incoming` of the contacts reaching in
    std::vector<std::uint32_t> incoming;        ///< contacts with j in the range and i before it
    std::vector<double> touching;               ///< touching / candidate pairs per range, last evaluation
    std::vector<std::uint8_t> moved;            ///< a range moved beyond half the skin (one step's check)

    std::size_t ranges() const noexcept { return particle.empty() ? 0 : particle.size() - 1; }

    /// `contacts` sorted by (i, j) (members i, j); `wall_candidates` sorted particle indices.
    /// Work per particle: its contacts as first body, plus a share for the reset, the walls and
    /// the integrator's pass.
    template <class Contact>
    void build(std::span<const Contact> contacts, std::size_t particle_count,
               std::span<const std::uint32_t> wall_candidates, std::size_t range_count) {
        const std::size_t n = particle_count, count = contacts.size();
        std::vector<std::uint32_t> run_start(n + 1, 0);
        for (const auto& c : contacts) ++run_start[c.i + 1];
        for (std::size_t i = 0; i < n; ++i) run_start[i + 1] += run_start[i];
        const double total = 2.0 * static_cast<double>(count) + static_cast<double>(n);
        particle.assign(range_count + 1, static_cast<std::uint32_t>(n));
        particle[0] = 0;
        std::size_t i = 0;
        for (std::size_t r = 1; r < range_count; ++r) {
            const double target = total * static_cast<double>(r) / static_cast<double>(range_count);
            while (i < n && 2.0 * run_start[i] + static_cast<double>(i) < target) ++i;
            particle[r] = static_cast<std::uint32_t>(i);
        }
        contact.resize(range_count + 1);
        wall.resize(range_count + 1);
        for (std::size_t r = 0; r <= range_count; ++r) {
            contact[r] = run_start[particle[r]];
            wall[r] = static_cast<std::uint32_t>(
                std::lower_bound(wall_candidates.begin(), wall_candidates.end(), particle[r]) -
                wall_candidates.begin());
        }
        const auto range_of = [&](std::uint32_t p) {
            return static_cast<std::size_t>(std::upper_bound(particle.begin(), particle.end(), p) - particle.begin() -
                                            1);
        };
        incoming_start.assign(range_count + 1, 0);
        std::vector<std::uint32_t> crossing;  // (contact, range of j) of contacts that cross
        for (std::size_t r = 0; r < range_count; ++r)
            for (std::size_t k = contact[r]; k < contact[r + 1]; ++k)
                if (contacts[k].j >= particle[r + 1]) {
                    const std::size_t to = range_of(contacts[k].j);
                    crossing.push_back(static_cast<std::uint32_t>(k));
                    crossing.push_back(static_cast<std::uint32_t>(to));
                    ++incoming_start[to + 1];
                }
        for (std::size_t r = 0; r < range_count; ++r) incoming_start[r + 1] += incoming_start[r];
        incoming.resize(incoming_start[range_count]);
        std::vector<std::uint32_t> fill(incoming_start.begin(), incoming_start.end() - 1);
        for (std::size_t m = 0; m < crossing.size(); m += 2) incoming[fill[crossing[m + 1]]++] = crossing[m];
        touching.assign(range_count, 0.0);
    }
};

/// For each particle, its contacts in increasing index (bit 0 of an entry: it is the second body):
/// the gather of buffered pair results sums them in the order of the one-thread scatter.
struct contact_incidence {
    std::vector<std::uint32_t> start;     ///< bounds per particle (particles + 1)
    std::vector<std::uint32_t> incident;  ///< (contact << 1) | second

    template <class Contact>
    void build(std::span<const Contact> contacts, std::size_t particle_count) {
        start.assign(particle_count + 1, 0);
        for (const auto& c : contacts) {
            ++start[c.i + 1];
            ++start[c.j + 1];
        }
        for (std::size_t i = 0; i < particle_count; ++i) start[i + 1] += start[i];
        incident.resize(2 * contacts.size());
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t k = 0; k < contacts.size(); ++k) {
            incident[fill[contacts[k].i]++] = static_cast<std::uint32_t>(k << 1);
            incident[fill[contacts[k].j]++] = static_cast<std::uint32_t>((k << 1) | 1u);
        }
    }
};

}  // namespace talus::engine
