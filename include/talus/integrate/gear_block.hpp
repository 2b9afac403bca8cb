#pragma once
// The arithmetic of integrate::gear on one particle's block of scaled derivatives: the predictor
// (Pascal's triangle), the corrector, the stores into the particles and the predicted arrays, and
// the fused 2D pass with x and y of each order in one SSE2 register. Stateless: gear.hpp holds the
// blocks and decides which pass runs.

#include <talus/core/dof.hpp>
#include <talus/core/parallel.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/periodic.hpp>

#include <array>
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace talus::integrate {

/// Corrector weights for the scaled derivatives r_k = dt^k / k! d^k x / dt^k, k = 0..5.
struct gear_coefficients {
    std::array<double, 6> c;
};
/// Gear's values for velocity-dependent forces (c0 = 3/16).
inline constexpr gear_coefficients gear_velocity_dependent{
    {3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
/// Gear's values for position-only forces (c0 = 3/20).
inline constexpr gear_coefficients gear_position_only{
    {3.0 / 20.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};

namespace detail {

/// gear's per-particle operations; one block is 6 x dof doubles, order-major.
struct gear_ops {
    // Flat views of the particle arrays: dof d < dim lives in position/velocity, the rest in
    // angle/angular_velocity; the compile-time loops below unroll fully.
    template <class Space>
    struct flat_view {
        static constexpr int dim = Space::dim;
        static constexpr int rot = Space::rotation_dim;
        double* x;
        double* v;
        double* th;
        double* w;
        const double* f;
        const double* tq;
        explicit flat_view(particle_set<Space>& p)
            : x(p.position.empty() ? nullptr : p.position[0].data()),
              v(p.velocity.empty() ? nullptr : p.velocity[0].data()),
              th(p.angle.empty() ? nullptr : &angular_component(p.angle[0], 0)),
              w(p.angular_velocity.empty() ? nullptr : &angular_component(p.angular_velocity[0], 0)),
              f(p.force.empty() ? nullptr : p.force[0].data()),
              tq(p.torque.empty() ? nullptr : &angular_component(p.torque[0], 0)) {}
    };

    /// The corrector on one particle's block r: its acceleration from force and torque, then
    /// every order moved by c_k times the mismatch of the predicted second order.
    template <const gear_coefficients& C, class Space>
    [[gnu::always_inline]] static inline void correct(double* r, const flat_view<Space>& fv, std::ptrdiff_t i,
                                                      const double* inv_m, const double* inv_i, double half_dt2) {
        constexpr int D = Space::dof, dim = Space::dim, rot = Space::rotation_dim;
        const auto& c = C.c;
        double a[D];
#pragma GCC unroll 3
        for (int d = 0; d < dim; ++d) a[d] = fv.f[i * dim + d] * inv_m[i];
#pragma GCC unroll 3
        for (int d = 0; d < rot; ++d) a[dim + d] = fv.tq[i * rot + d] * inv_i[i];
#pragma GCC unroll 6
        for (int d = 0; d < D; ++d) {
            const double delta = a[d] * half_dt2 - r[2 * D + d];
#pragma GCC unroll 6
            for (int k = 0; k < 6; ++k) r[k * D + d] += c[k] * delta;
        }
    }

    /// The predictor on one particle's block: r <- P r (Pascal's triangle).
    template <int D>
    [[gnu::always_inline]] static inline void predict(double* r) {
#pragma GCC unroll 6
        for (int d = 0; d < D; ++d) {
            double* q = r + d;
            q[0] += q[D] + q[2 * D] + q[3 * D] + q[4 * D] + q[5 * D];
            q[D] += 2 * q[2 * D] + 3 * q[3 * D] + 4 * q[4 * D] + 5 * q[5 * D];
            q[2 * D] += 3 * q[3 * D] + 6 * q[4 * D] + 10 * q[5 * D];
            q[3 * D] += 4 * q[4 * D] + 10 * q[5 * D];
            q[4 * D] += 5 * q[5 * D];
        }
    }

    /// axes.wrap on the position values r[0..dim) (same formula, so the same bits).
    template <int dim>
    [[gnu::always_inline]] static inline void wrap(double* r, const periodic_axes& axes) {
        for (int a = 0; a < dim; ++a)
            if (axes.periodic[a]) r[a] = axes.wrapped(a, r[a]);
    }

    /// Position, velocity and angular velocity of a (predicted) block into the predicted arrays.
    template <class Space, class Predicted>
    [[gnu::always_inline]] static inline void store_predicted(Predicted& q, std::size_t i, const double* r,
                                                              double inv_dt) {
        constexpr int D = Space::dof, dim = Space::dim, rot = Space::rotation_dim;
        double* x = q.position[0].data() + i * dim;
        double* v = q.velocity[0].data() + i * dim;
        double* w = &angular_component(q.angular_velocity[0], 0) + i * rot;
#pragma GCC unroll 3
        for (int d = 0; d < dim; ++d) {
            x[d] = r[d];
            v[d] = r[D + d] * inv_dt;
        }
#pragma GCC unroll 3
        for (int d = 0; d < rot; ++d) w[d] = r[D + dim + d] * inv_dt;
    }

    /// Two doubles in one SSE2 register (GCC vector extension): the x and y values of one order.
    typedef double pair2 __attribute__((vector_size(16)));
    static pair2 load2(const double* a) {
        pair2 v;
        std::memcpy(&v, a, sizeof v);
        return v;
    }
    static void store2(double* a, pair2 v) { std::memcpy(a, &v, sizeof v); }
    /// predict on the six orders of one degree of freedom (T = double) or two (T = pair2);
    /// the same operations per value, so the same bits.
    template <class T>
    [[gnu::always_inline]] static inline void predict_orders(T* q) {
        q[0] += q[1] + q[2] + q[3] + q[4] + q[5];
        q[1] += 2.0 * q[2] + 3.0 * q[3] + 4.0 * q[4] + 5.0 * q[5];
        q[2] += 3.0 * q[3] + 6.0 * q[4] + 10.0 * q[5];
        q[3] += 4.0 * q[4] + 10.0 * q[5];
        q[4] += 5.0 * q[5];
    }
    template <const gear_coefficients& C, class T>
    [[gnu::always_inline]] static inline void correct_orders(T* q, T delta) {
        const auto& c = C.c;
#pragma GCC unroll 6
        for (int k = 0; k < 6; ++k) q[k] += c[k] * delta;
    }
    /// wrap on a packed pair, in registers (going through memory stalls store forwarding).
    [[gnu::always_inline]] static inline void wrap_pair(pair2& x, const periodic_axes& axes) {
        double x0 = x[0], x1 = x[1];
        if (axes.periodic[0]) x0 = axes.wrapped(0, x0);
        if (axes.periodic[1]) x1 = axes.wrapped(1, x1);
        x = pair2{x0, x1};
    }

    /// Spaces whose fused pass is correct_and_predict_2d (gear then holds the prediction only).
    template <class Space>
    static constexpr bool uses_2d_pass =
        Space::dim == 2 && Space::rotation_dim == 1 && std::is_same_v<typename Space::angular, double>;

    /// correct_and_predict for 2D (x, y, angle): x and y packed in one register per order.
    /// `next_block`: the held prediction, 18 doubles per particle, read and replaced by the next one.
    template <const gear_coefficients& C, class Space, class Predicted>
    static void correct_and_predict_2d(particle_set<Space>& p, Predicted& q, double* next_block, double inv_dt,
                                       double half_dt2, const periodic_axes& axes, [[maybe_unused]] int threads,
                                       std::size_t first_particle, std::size_t last_particle) {
        const auto first = static_cast<std::ptrdiff_t>(first_particle), n = static_cast<std::ptrdiff_t>(last_particle);
        const double* f = p.force[0].data();
        const double* tq = p.torque.data();
        const double* inv_m = p.inverse_mass.data();
        const double* inv_i = p.inverse_inertia.data();
        double* x = p.position[0].data();
        double* v = p.velocity[0].data();
        double* th = p.angle.data();
        double* w = p.angular_velocity.data();
        double* qx = q.position[0].data();
        double* qv = q.velocity[0].data();
        double* qw = q.angular_velocity.data();
        const bool periodic = axes.any();
        TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = first; i < n; ++i) {
            double* pr = next_block + 18 * i;
            pair2 xy[6];
            double a[6];
            // This step's prediction, as the forces saw it: stored by the last pass (the same
            // values the predictor would derive from the block again).
#pragma GCC unroll 6
            for (int k = 0; k < 6; ++k) {
                xy[k] = load2(pr + 3 * k);
                a[k] = pr[3 * k + 2];
            }
            const pair2 delta_xy = load2(f + 2 * i) * inv_m[i] * half_dt2 - xy[2];
            const double delta_a = tq[i] * inv_i[i] * half_dt2 - a[2];
            correct_orders<C>(xy, delta_xy);
            correct_orders<C>(a, delta_a);
            if (periodic) wrap_pair(xy[0], axes);
            store2(x + 2 * i, xy[0]);
            store2(v + 2 * i, xy[1] * inv_dt);
            th[i] = a[0];
            w[i] = a[1] * inv_dt;
            predict_orders(xy);  // the next step's prediction
            predict_orders(a);
            if (periodic) wrap_pair(xy[0], axes);
            store2(qx + 2 * i, xy[0]);
            store2(qv + 2 * i, xy[1] * inv_dt);
            qw[i] = a[1] * inv_dt;
#pragma GCC unroll 6
            for (int k = 0; k < 6; ++k) {
                store2(pr + 3 * k, xy[k]);
                pr[3 * k + 2] = a[k];
            }
        }
    }

    /// Position, velocity, angle and angular velocity of a block into the particles.
    template <class Space>
    static void store(const flat_view<Space>& fv, std::size_t i, const double* r, double inv_dt) {
        constexpr int D = Space::dof, dim = Space::dim, rot = Space::rotation_dim;
#pragma GCC unroll 3
        for (int d = 0; d < dim; ++d) {
            fv.x[i * dim + d] = r[d];
            fv.v[i * dim + d] = r[D + d] * inv_dt;
        }
#pragma GCC unroll 3
        for (int d = 0; d < rot; ++d) {
            fv.th[i * rot + d] = r[dim + d];
            fv.w[i * rot + d] = r[D + dim + d] * inv_dt;
        }
    }
};

}  // namespace detail

}  // namespace talus::integrate
