#pragma once
// simulation's force passes: gravity, then pair and wall contacts (one thread, or several through
// a per-contact buffer and a per-particle gather that sums in the one-thread order). The packed
// kernel on several threads: range_pass.hpp.

#include <talus/engine/simulation.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace talus {

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <class Update>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::evaluate_predicted_forces(
    double t, Update&& update) {
    if (wall_cache_.size() != particles_.size() || predicted_.position.size() != particles_.size() ||
        predicted_.velocity.size() != particles_.size() || predicted_.angular_velocity.size() != particles_.size())
        throw invalid_parameter("particles", "count changed since initialize(); call initialize() again");
#if defined(__SSE2__)
    const bool swap_after = double_buffered() && !std::is_same_v<std::decay_t<Update>, no_update>;
    if constexpr (packed_kernel &&
                  requires { neighbors_.needs_rebuild_in(predicted_.position, axes_, std::size_t{}, std::size_t{}); }) {
        if (threads_ > 1 && built_ && !particles_.empty() &&
            neighbors_.needs_rebuild_in(predicted_.position, axes_, 0, 0).has_value()) {
            if (axes_.any()) step_region<true>(t, update);
            else step_region<false>(t, update);
            if (swap_after) swap_predicted();
            return;
        }
    }
#endif
    {
        position_loan lent(particles_.position, predicted_.position);
        if (!built_ || needs_rebuild()) rebuild_contacts();
    }
    compute_forces(t, {predicted_.position, predicted_.velocity, predicted_.angular_velocity}, update);
    if (swap_after) swap_predicted();
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <class Update>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::compute_forces(
    double t, const kinematics_view& kin, const Update& update) {
    const double history_dt = t - history_time_;
#if defined(__SSE2__)
    if constexpr (packed_kernel) {
        if (threads_ > 1 && !particles_.empty()) {
            if (axes_.any()) owned_range_forces<true>(history_dt, kin, update);
            else owned_range_forces<false>(history_dt, kin, update);
            return;
        }
    }
#endif
    auto& p = particles_;
    const auto n = static_cast<std::ptrdiff_t>(p.size());
    TALUS_PARALLEL_FOR(threads_)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
        p.force[i] = p.mass[i] * gravity_;
        p.torque[i] = angular_zero<angular>();
    }
    if (axes_.any()) {
        add_pair_forces<true>(history_dt, kin);
    } else {
        add_pair_forces<false>(history_dt, kin);
    }
    add_wall_forces(history_dt, kin);
    if constexpr (!std::is_same_v<Update, no_update>) update(0, particles_.size(), threads_);
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline auto simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::pair_force(
    const pair_cache& cache, const vector& normal, double overlap, double r1, double r2, const vector& v1,
    const vector& v2, const angular& w1, const angular& w2, const history_type& h, double history_dt,
    history_type* h_out) -> pair_result {
    // Arms to the contact point in the middle of the overlap: arm1 + arm2 = the centre
    // distance, so the tangential force pair exerts no net torque (angular momentum is kept).
    const vector arm1 = (r1 - 0.5 * overlap) * normal;
    const vector arm2 = (r2 - 0.5 * overlap) * normal;
    // Velocity of the contact point of 1 relative to that of 2, rotation included.
    const vector v_rel = v1 - v2 + cross(w1, arm1) + cross(w2, arm2);
    const double v_n = v_rel.dot(normal);  // > 0: approaching, overlap growing
    const double f_n = Contact::normal::force(cache.normal, overlap, v_n);
    const vector v_t = v_rel - v_n * normal;
    history_type scratch{};
    const vector f_t =
        Contact::tangential::force(cache.tangential, f_n, v_t, normal, h, history_dt, h_out ? *h_out : scratch);
    return {vector(f_t - f_n * normal), cross(arm1, f_t), cross(arm2, f_t)};
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::add_pair_forces(
    double history_dt, const kinematics_view& kin) {
    if constexpr (Space::dim == 2) {
        add_pair_forces_2d<Periodic>(history_dt, kin);
    } else {
        auto& p = particles_;
        for (std::size_t k = 0; k < contacts_.size(); ++k) {
            const auto& c = contacts_[k];
            vector d = kin.position[c.j] - kin.position[c.i];
            if constexpr (Periodic) axes_.minimum_image(d);
            const double reach = p.radius[c.i] + p.radius[c.j];
            const double dist2 = d.squaredNorm();
            if (dist2 >= reach * reach) {
                if constexpr (has_history) pending_[k] = history_type{};
                continue;
            }
            const double dist = std::sqrt(dist2);
            const vector normal = d / dist;
            history_type* h_out = nullptr;
            if constexpr (has_history) h_out = &pending_[k];
            const auto [f, torque_i, torque_j] =
                pair_force(c.cache, normal, reach - dist, p.radius[c.i], p.radius[c.j], kin.velocity[c.i],
                           kin.velocity[c.j], kin.angular_velocity[c.i], kin.angular_velocity[c.j],
                           has_history ? history_[k] : history_type{}, history_dt, h_out);
            p.force[c.i] += f;
            p.force[c.j] -= f;
            p.torque[c.i] += torque_i;
            p.torque[c.j] += torque_j;
        }
    }
}

// 2D pair forces. One thread: scatter, with the force on i kept in registers over its run of
// pairs (pairs are sorted by i). Several threads (laws without the packed kernel): each
// contact's result goes to a buffer, then every particle sums its contacts in increasing
// contact index — the very order of the scatter, so the bits do not depend on the thread count.
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::add_pair_forces_2d(
    double history_dt, const kinematics_view& kin) {
    if (particles_.empty()) return;
    const flat_2d a = view_2d(kin);
    const std::size_t count = contacts_.size();
#if defined(__SSE2__)
    if constexpr (packed_kernel) {
        if (threads_ <= 1) {
            // When many candidates do not touch (a creeping bed: a quarter), batches: first
            // the touching ones, then those through the packed kernel; in a settled bed (a
            // tenth) filtering costs more than it saves. Skipped pairs would add exact zeros,
            // so the choice, made from the last evaluation, does not change any bit.
            if (touching_fraction_ > 0.85) {
                const std::size_t touched = packed_contacts<Periodic, packed_output::scatter>(a, 0, count);
                touching_fraction_ = static_cast<double>(touched) / static_cast<double>(count);
                return;
            }
            std::size_t touched = 0;
            std::uint32_t touching[packed_chunk];
            for (std::size_t begin = 0; begin < count; begin += packed_chunk) {
                const std::size_t end = std::min(begin + packed_chunk, count);
                const std::size_t m = touching_contacts<Periodic>(a, begin, end, touching);
                packed_contacts<Periodic, packed_output::scatter>(a, 0, m, touching);
                touched += m;
            }
            touching_fraction_ = static_cast<double>(touched) / static_cast<double>(count);
            return;
        }
        // Several threads: compute_forces goes to owned_range_forces instead.
    }
#endif
    if (threads_ <= 1) {
        std::size_t k = 0;
        while (k < count) {
            const std::size_t i = contacts_[k].i;
            Eigen::Vector2d fi = Eigen::Vector2d::Map(a.f + 2 * i);
            double tqi = a.tq[i];
            for (; k < count && contacts_[k].i == i; ++k) {
                Eigen::Vector2d fk;
                double ti, tj;
                if (!contact_2d<Periodic>(a, k, history_dt, fk, ti, tj)) continue;
                const std::size_t j = contacts_[k].j;
                fi += fk;
                Eigen::Vector2d::Map(a.f + 2 * j) -= fk;
                tqi += ti;
                a.tq[j] += tj;
            }
            Eigen::Vector2d::Map(a.f + 2 * i) = fi;
            a.tq[i] = tqi;
        }
        return;
    }
    pair_buffer_.resize(4 * count);
    touching_.resize(count);
    double* buffer = pair_buffer_.data();
    std::uint8_t* touching = touching_.data();
    const auto signed_count = static_cast<std::ptrdiff_t>(count);
    TALUS_PARALLEL_FOR(threads_)
    for (std::ptrdiff_t k = 0; k < signed_count; ++k) {
        double* out = buffer + 4 * k;
        Eigen::Vector2d fk;
        touching[k] = contact_2d<Periodic>(a, static_cast<std::size_t>(k), history_dt, fk, out[2], out[3]);
        out[0] = fk.x();
        out[1] = fk.y();
    }
    gather_pairs(a, buffer, touching);
}

// Threaded pair forces, second half: every particle sums its contacts' buffered results in
// increasing contact index (the order of the serial scatter). `touching` null: all count.
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::gather_pairs(
    const flat_2d& a, const double* buffer, const std::uint8_t* touching) {
    const auto n = static_cast<std::ptrdiff_t>(particles_.size());
    const std::uint32_t* start = incidence_.start.data();
    const std::uint32_t* incident = incidence_.incident.data();
    TALUS_PARALLEL_FOR(threads_)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
        double fx = a.f[2 * i], fy = a.f[2 * i + 1], tq = a.tq[i];
        for (std::uint32_t m = start[i]; m < start[i + 1]; ++m) {
            const std::uint32_t k = incident[m] >> 1;
            if (touching && !touching[k]) continue;
            const double* out = buffer + 4 * static_cast<std::size_t>(k);
            if (incident[m] & 1u) {  // i is the second body of contact k
                fx -= out[0];
                fy -= out[1];
                tq += out[3];
            } else {
                fx += out[0];
                fy += out[1];
                tq += out[2];
            }
        }
        a.f[2 * i] = fx;
        a.f[2 * i + 1] = fy;
        a.tq[i] = tq;
    }
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline auto simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::view_2d(const kinematics_view& kin)
    -> flat_2d {
    auto& p = particles_;
    return {kin.position[0].data(), kin.velocity[0].data(), kin.angular_velocity.data(),
            p.radius.data(),        p.force[0].data(),      p.torque.data(),
            axes_.length[0]};
}

// One 2D contact: the same physics as pair_force on flat arrays. Returns false when the pair
// does not touch; otherwise the force on i and the torques on i and j. Kept in packed
// Eigen form throughout: mixing scalar and packed halves costs store-forwarding stalls.
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
template <bool Periodic>
inline bool simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::contact_2d(
    const flat_2d& a, std::size_t k, double history_dt, Eigen::Vector2d& force_i, double& torque_i, double& torque_j) {
    using V = Eigen::Vector2d;
    const contact_entry& c = contacts_[k];
    const std::size_t i = c.i, j = c.j;
    V d = V::Map(a.x + 2 * j) - V::Map(a.x + 2 * i);
    if constexpr (Periodic) d.x() -= a.period * std::nearbyint(d.x() / a.period);
    const double ri = a.rad[i], rj = a.rad[j];
    const double reach = ri + rj;
    const double dist2 = d.squaredNorm();
    if (dist2 >= reach * reach) {
        if constexpr (has_history) pending_[k] = history_type{};
        return false;
    }
    const double dist = std::sqrt(dist2);
    const V n = d * (1.0 / dist);
    const double overlap = reach - dist;
    // Arms to the middle of the overlap (as pair_force).
    const double arm_i = ri - 0.5 * overlap, arm_j = rj - 0.5 * overlap;
    // Contact-point velocity of i relative to j: v_i - v_j + w_i x (arm_i n) + w_j x (arm_j n).
    const double spin = a.w[i] * arm_i + a.w[j] * arm_j;
    const V v_rel = V::Map(a.v + 2 * i) - V::Map(a.v + 2 * j) + spin * V(-n.y(), n.x());
    const double vn = v_rel.dot(n);
    const double fn = Contact::normal::force(c.cache.normal, overlap, vn);
    const V vt = v_rel - vn * n;
    history_type scratch{};
    history_type* h_out = &scratch;
    if constexpr (has_history) h_out = &pending_[k];
    const V ft = Contact::tangential::force(c.cache.tangential, fn, vt, n, has_history ? history_[k] : history_type{},
                                            history_dt, *h_out);
    force_i = ft - fn * n;
    const double n_cross_ft = n.x() * ft.y() - n.y() * ft.x();
    torque_i = arm_i * n_cross_ft;
    torque_j = arm_j * n_cross_ft;
    return true;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::add_wall_forces(
    double history_dt, const kinematics_view& kin) {
    if constexpr (has_history) wall_pending_.assign(particles_.size() * boundary_.wall_count(), history_type{});
    add_wall_forces(history_dt, kin, 0, wall_candidates_.size());
}

// Wall forces of wall_candidates_[first, last).
template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::add_wall_forces(
    double history_dt, const kinematics_view& kin, std::size_t first, std::size_t last) {
    auto& p = particles_;
    const std::size_t walls = boundary_.wall_count();
    for (std::size_t m = first; m < last; ++m) {
        const std::uint32_t i = wall_candidates_[m];
        boundary_.for_each_wall_contact(
            kin.position[i], p.radius[i], [&](std::size_t w, double overlap, const vector& n) {
                history_type* h_out = nullptr;
                if constexpr (has_history) h_out = &wall_pending_[i * walls + w];
                const auto r =
                    pair_force(wall_cache_[i], n, overlap, p.radius[i], 0.0, kin.velocity[i], vector::Zero(),
                               kin.angular_velocity[i], angular_zero<angular>(),
                               has_history ? wall_history_[i * walls + w] : history_type{}, history_dt, h_out);
                p.force[i] += r.force;
                p.torque[i] += r.torque_first;
            });
    }
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline void simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::evaluate_normal_forces(double t) {
    static_assert(Space::dim == 2 && std::is_same_v<angular, double>,
                  "evaluate_normal_forces: implemented for 2D spaces");
    if (wall_cache_.size() != particles_.size())
        throw invalid_parameter("particles", "count changed since initialize(); call initialize() again");
    if (!built_ || needs_rebuild()) rebuild_contacts();
    (void)t;
    auto& p = particles_;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        p.force[i] = p.mass[i] * gravity_;
        p.torque[i] = 0.0;
    }
    // Room for every candidate (the buffer only grows: no per-step allocation or zeroing).
    const std::size_t bound = contacts_.size() + wall_candidates_.size() * boundary_.wall_count();
    if (frames_.size() < bound) frames_.resize(bound);
    contact_frame* out = frames_.data();
    std::size_t count = 0;
    const double* x = p.position[0].data();
    const double* v = p.velocity[0].data();
    const double* rad = p.radius.data();
    double* f = p.force[0].data();
    const double period = axes_.length[0];
    const bool periodic = axes_.any();
    for (const contact_entry& c : contacts_) {
        const std::size_t i = c.i, j = c.j;
        double dx = x[2 * j] - x[2 * i];
        const double dy = x[2 * j + 1] - x[2 * i + 1];
        if (periodic) dx -= period * std::nearbyint(dx / period);
        const double reach = rad[i] + rad[j], dist2 = dx * dx + dy * dy;
        if (!(dist2 < reach * reach)) continue;
        const double dist = std::sqrt(dist2), inv = 1.0 / dist;
        const double nx = dx * inv, ny = dy * inv, overlap = reach - dist;
        const double vn = (v[2 * i] - v[2 * j]) * nx + (v[2 * i + 1] - v[2 * j + 1]) * ny;
        const double fn = Contact::normal::force(c.cache.normal, overlap, vn);
        f[2 * i] -= fn * nx, f[2 * i + 1] -= fn * ny;
        f[2 * j] += fn * nx, f[2 * j + 1] += fn * ny;
        out[count++] = {c.i,
                        c.j,
                        (std::uint64_t{c.i} << 32) | c.j,
                        -ny,
                        nx,
                        rad[i] - 0.5 * overlap,
                        rad[j] - 0.5 * overlap,
                        fn,
                        c.cache.tangential};
    }
    pair_frames_ = count;
    for (const std::uint32_t i : wall_candidates_) {
        boundary_.for_each_wall_contact(
            p.position[i], p.radius[i], [&](std::size_t w, double overlap, const vector& nw) {
                const double vn = p.velocity[i].dot(nw);
                const double fn = Contact::normal::force(wall_cache_[i].normal, overlap, vn);
                p.force[i] -= fn * nw;
                out[count++] = {i,       wall_body, (std::uint64_t{i} << 32) | w,
                                -nw.y(), nw.x(),    p.radius[i] - 0.5 * overlap,
                                0.0,     fn,        wall_cache_[i].tangential};
            });
    }
    frame_count_ = count;
}

}  // namespace talus
