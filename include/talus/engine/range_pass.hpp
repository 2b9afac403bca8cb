#pragma once
// simulation's pair and wall forces for the packed kernel on several threads: each thread owns
// contiguous particle ranges (engine/thread_partition.hpp) and sums their forces in the order of
// the one-thread scatter, so the bits do not depend on the thread count.

#include <talus/engine/simulation.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <type_traits>

#if defined(__SSE2__)
namespace talus {

// evaluate_predicted_forces(t, update) on several threads in one parallel region: the skin
// check per range, a barrier, the rebuild (one thread) when any range moved too far, then
// owned_range_forces' work. Same decisions and sums as the separate passes: same bits.
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic, class Update>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::step_region(double t,
                                                                                            const Update& update) {
    const double history_dt = t - history_time_;
    const kinematics_view kin{predicted_.position, predicted_.velocity, predicted_.angular_velocity};
    const flat_2d a = view_2d(kin);  // the loan swaps buffers and back: the pointers stay valid
    const std::size_t ranges = partition_.ranges();
    partition_.moved.assign(ranges, 0);
    std::exception_ptr failure;
    TALUS_PARALLEL(threads_) {
        const auto stride = static_cast<std::size_t>(thread_count());
        const auto own = static_cast<std::size_t>(thread_index());
        for (std::size_t r = own; r < ranges; r += stride)
            partition_.moved[r] = *neighbors_.needs_rebuild_in(predicted_.position, axes_, partition_.particle[r],
                                                               partition_.particle[r + 1]);
        TALUS_BARRIER
        bool moved = false;
        for (const std::uint8_t m : partition_.moved) moved = moved || m;
        if (moved) {
            TALUS_SINGLE {
                try {
                    position_loan lent(particles_.position, predicted_.position);
                    rebuild_contacts();
                } catch (...) {
                    failure = std::current_exception();
                }
            }  // implicit barrier: every thread sees the new contacts and ranges
        }
        if (!failure) {
            for (std::size_t r = own; r < ranges; r += stride) range_forces<Periodic>(a, history_dt, kin, r);
            if constexpr (!std::is_same_v<Update, no_update>) {
                // The update writes the spare prediction buffer, which no range reads: it
                // starts as soon as its own range's forces are complete.
                if (!double_buffered()) {
                    TALUS_BARRIER
                }
                for (std::size_t r = own; r < ranges; r += stride)
                    update(partition_.particle[r], partition_.particle[r + 1], 1);
            }
        }
    }
    if (failure) std::rethrow_exception(failure);
}

// Several threads, the packed kernel: the particles are cut into contiguous ranges, one per
// thread, with about equal work. A range's thread resets its particles' forces, adds the
// shares of the contacts that reach into it from earlier ranges (j here, i before: their
// indices precede all of this range's contacts), scatters its own contacts (i here; j's share
// only when j is here too) and adds its wall contacts. So every particle's sum takes its terms
// in increasing contact index, the order of the one-thread scatter: the same bits. A contact
// that crosses ranges is evaluated twice (once for each side); no buffer, no barrier.
// Then, after a barrier, update() on each range by the same thread (its forces are warm).
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic, class Update>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::owned_range_forces(
    double history_dt, const kinematics_view& kin, const Update& update) {
    const flat_2d a = view_2d(kin);
    const std::size_t ranges = partition_.ranges();
    TALUS_PARALLEL(threads_) {
        const auto stride = static_cast<std::size_t>(thread_count());
        const auto own = static_cast<std::size_t>(thread_index());
        for (std::size_t r = own; r < ranges; r += stride) range_forces<Periodic>(a, history_dt, kin, r);
        if constexpr (!std::is_same_v<Update, no_update>) {
            if (!double_buffered()) {
                TALUS_BARRIER
            }
            for (std::size_t r = own; r < ranges; r += stride)
                update(partition_.particle[r], partition_.particle[r + 1], 1);
        }
    }
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::range_forces(const flat_2d& a,
                                                                                             double history_dt,
                                                                                             const kinematics_view& kin,
                                                                                             std::size_t r) {
    auto& p = particles_;
    const std::size_t first = partition_.particle[r], last = partition_.particle[r + 1];
    for (std::size_t i = first; i < last; ++i) {
        p.force[i] = p.mass[i] * gravity_;
        p.torque[i] = angular_zero<angular>();
    }
    packed_contacts<Periodic, packed_output::scatter_second>(
        a, partition_.incoming_start[r], partition_.incoming_start[r + 1], partition_.incoming.data());
    const std::size_t begin = partition_.contact[r], end = partition_.contact[r + 1];
    std::size_t touched = 0;
    if (partition_.touching[r] > 0.85) {  // as add_pair_forces_2d: filter only when many do not touch
        touched = packed_contacts<Periodic, packed_output::scatter_own>(a, begin, end, nullptr, last);
    } else {
        std::uint32_t touching[packed_chunk];
        for (std::size_t from = begin; from < end; from += packed_chunk) {
            const std::size_t to = std::min(from + packed_chunk, end);
            const std::size_t m = touching_contacts<Periodic>(a, from, to, touching);
            packed_contacts<Periodic, packed_output::scatter_own>(a, 0, m, touching, last);
            touched += m;
        }
    }
    partition_.touching[r] = end > begin ? static_cast<double>(touched) / static_cast<double>(end - begin) : 1.0;
    add_wall_forces(history_dt, kin, partition_.wall[r], partition_.wall[r + 1]);
}

}  // namespace talus
#endif
