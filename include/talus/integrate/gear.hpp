#pragma once
// Gear predictor-corrector, 6 values (5th order), for second-order equations of motion.
// Coefficients and the measured convergence order: docs/model.md.

#include <talus/core/dof.hpp>
#include <talus/core/parallel.hpp>
#include <talus/drive/impose.hpp>
#include <talus/integrate/concepts.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <string_view>
#include <vector>

namespace talus::integrate {

/// Corrector weights for the scaled derivatives r_k = dt^k / k! d^k x / dt^k, k = 0..5.
struct gear_coefficients {
    std::array<double, 6> c;
};
/// Gear's values for velocity-dependent forces (c0 = 3/16).
inline constexpr gear_coefficients gear_velocity_dependent{{3.0 / 16.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};
/// Gear's values for position-only forces (c0 = 3/20).
inline constexpr gear_coefficients gear_position_only{{3.0 / 20.0, 251.0 / 360.0, 1.0, 11.0 / 18.0, 1.0 / 6.0, 1.0 / 60.0}};

/// The Gear state of each particle is one contiguous block of 6 x dof doubles
/// (order-major: r0[dof], r1[dof], ...), so one pass touches one cache-friendly block.
template <const gear_coefficients& Coefficients = gear_velocity_dependent>
class gear {
public:
    static constexpr std::string_view name() { return "gear6"; }
    static constexpr const gear_coefficients& coefficients() { return Coefficients; }
    /// The method's order (from an exact start; initialize's zero start gives 2): integrate/test_gear.cpp.
    static constexpr int order_value = 5;
    /// The largest stable lambda dt for x'' = -lambda x', both coefficient sets: integrate/test_gear.cpp.
    static constexpr double damping_stability_limit = 0.164;

    template <class System>
    void initialize(System& s, double t, double dt) {
        using space_t = typename System::space_type;
        constexpr int D = space_t::dof;
        auto& p = s.particles();
        dt_ = dt;
        s.evaluate_forces(t);
        block_.assign(p.size() * 6 * D, 0.0);
        predicted_block_.clear();
        holds_prediction_ = false;
        predicted_ = false;
        for (std::size_t i = 0; i < p.size(); ++i) {
            double* r = &block_[i * 6 * D];
            for (int d = 0; d < D; ++d) {
                r[d] = coordinate(p, i, d);
                r[D + d] = rate(p, i, d) * dt;
                r[2 * D + d] = acceleration(p, i, d) * dt * dt / 2.0;
            }
        }
        impose(s, t);
    }

    template <class System>
    void step(System& s, double t, double dt) {
        using space_t = typename System::space_type;
        constexpr int D = space_t::dof;
        auto& p = s.particles();
        if (std::as_const(*this).state().size() != p.size() * 6 * D) initialize(s, t, dt);
        if (dt != dt_) {
            // A held prediction is for t + dt_: back to the corrected values at t first.
            if (holds_prediction_) release_prediction(D);
            rescale(dt / dt_, D), dt_ = dt, predicted_ = false;
        }
        const auto axes = s.periodicity();
        int threads = 1;
        if constexpr (requires { s.threads(); }) threads = s.threads();
        if constexpr (requires { s.predicted(); s.evaluate_predicted_forces(t); }) {
            // Fused: the corrector of this step and the predictor of the next share one pass over
            // the block; the prediction goes to s.predicted(), so the particles always hold the
            // corrected state. Same operations in the same order as the two-pass form: same bits.
            auto& q = s.predicted();
            if (!predicted_ || q.position.size() != p.size()) {
                if (holds_prediction_) fill_predicted<space_t>(q, 1.0 / dt, threads);
                else predict_only<space_t>(p, q, 1.0 / dt, axes, threads);
            }
            impose_predicted(s, q, t + dt);
            const double inv_dt = 1.0 / dt, half_dt2 = 0.5 * dt * dt;
            // The next prediction goes where the system asks (a spare buffer it swaps in, or q).
            auto& q_next = [&]() -> decltype(q)& {
                if constexpr (requires { s.next_predicted(); }) return s.next_predicted();
                else return q;
            }();
            const auto pass = [&](std::size_t first, std::size_t last, int pass_threads) {
                correct_and_predict<space_t>(p, q_next, inv_dt, half_dt2, axes, pass_threads, first, last);
            };
            if constexpr (requires { s.evaluate_predicted_forces(t, pass); }) {
                // The system runs the pass per particle range once its forces are complete (one
                // parallel region for forces and pass).
                s.evaluate_predicted_forces(t + dt, pass);
            } else {
                s.evaluate_predicted_forces(t + dt);
                pass(0, p.size(), threads);
            }
            predicted_ = true;
            impose(s, t + dt);
            s.end_step(t + dt);
        } else {
            if (holds_prediction_)
                throw std::logic_error("gear: holds the fused 2D pass's prediction; a system without predicted() cannot continue from it");
            predict<space_t>(p, 1.0 / dt, axes, threads);
            impose(s, t + dt);
            s.evaluate_forces(t + dt);
            correct<space_t>(p, 1.0 / dt, 0.5 * dt * dt, axes, threads);
            impose(s, t + dt);
            s.end_step(t + dt);
        }
    }

    /// What the integrator carries from one step to the next: the corrected scaled derivatives
    /// r_k = dt^k/k! x^(k) of every particle, or, once the fused 2D pass has run, the prediction
    /// P r for the coming step (holds_prediction()). That pass uses the corrected values once and
    /// does not store them (that store was 4-7 % of a step); the prediction continues the run
    /// bit for bit, which is why checkpoints save whichever is held.
    bool holds_prediction() const noexcept { return holds_prediction_; }
    /// The scaled derivative r_k of particle i, dof d, of the held block (see holds_prediction()).
    double scaled_derivative(std::size_t i, int order, int d, int dof_count) const {
        return state()[i * 6 * dof_count + order * dof_count + d];
    }
    const std::vector<double>& state() const noexcept { return holds_prediction_ ? predicted_block_ : block_; }
    /// Mutable access (edits, checkpoint restore): the next step starts from the edited block.
    std::vector<double>& state() noexcept {
        predicted_ = false;
        return holds_prediction_ ? predicted_block_ : block_;
    }
    /// Restores a held prediction (a checkpoint of a run whose fused 2D pass had run).
    void restore_prediction(std::vector<double> prediction) {
        predicted_block_ = std::move(prediction);
        std::vector<double>().swap(block_);
        holds_prediction_ = true;
        predicted_ = false;
    }

    /// Checkpoint state: the held block, the corrected one ("integrator.gear_state") or the
    /// prediction of the coming step ("integrator.gear_prediction"); either kind loads.
    template <class Writer>
    void save_checkpoint(Writer& w) const {
        w.put(holds_prediction() ? "integrator.gear_prediction" : "integrator.gear_state", state());
    }
    /// `dof_count`: particles x dof; called after initialize, whose block it replaces.
    template <class Reader>
    void load_checkpoint(const Reader& r, std::size_t dof_count) {
        if (r.contains("integrator.gear_prediction"))
            restore_prediction(r.template get_vector<double>("integrator.gear_prediction", dof_count * 6));
        else
            state() = r.template get_vector<double>("integrator.gear_state", dof_count * 6);
    }

private:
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

    template <class Space>
    void predict(particle_set<Space>& p, double inv_dt, const periodic_axes& axes, [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        const flat_view<Space> fv(p);
        const auto n = static_cast<std::ptrdiff_t>(p.size());
        double* block = block_.data();
TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double* r = block + i * 6 * D;
#pragma GCC unroll 6
            for (int d = 0; d < D; ++d) {
                double* q = r + d;
                q[0] += q[D] + q[2 * D] + q[3 * D] + q[4 * D] + q[5 * D];
                q[D] += 2 * q[2 * D] + 3 * q[3 * D] + 4 * q[4 * D] + 5 * q[5 * D];
                q[2 * D] += 3 * q[3 * D] + 6 * q[4 * D] + 10 * q[5 * D];
                q[3 * D] += 4 * q[4 * D] + 10 * q[5 * D];
                q[4 * D] += 5 * q[5 * D];
            }
            store<Space>(fv, i, r, inv_dt);
        }
        if (axes.any()) wrap_all(p, axes);
    }

    template <class Space>
    void correct(particle_set<Space>& p, double inv_dt, double half_dt2, const periodic_axes& axes,
                 [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        const flat_view<Space> fv(p);
        const auto n = static_cast<std::ptrdiff_t>(p.size());
        double* block = block_.data();
        const double* inv_m = p.inverse_mass.data();
        const double* inv_i = p.inverse_inertia.data();
TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double* r = block + i * 6 * D;
            correct_block<Space>(r, fv, i, inv_m, inv_i, half_dt2);
            store<Space>(fv, i, r, inv_dt);
        }
        if (axes.any()) wrap_all(p, axes);
    }

    /// The corrector on one particle's block r: its acceleration from force and torque, then
    /// every order moved by c_k times the mismatch of the predicted second order.
    template <class Space>
    [[gnu::always_inline]] static inline void correct_block(double* r, const flat_view<Space>& fv, std::ptrdiff_t i,
                                                            const double* inv_m, const double* inv_i, double half_dt2) {
        constexpr int D = Space::dof, dim = Space::dim, rot = Space::rotation_dim;
        const auto& c = Coefficients.c;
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
    [[gnu::always_inline]] static inline void predict_block(double* r) {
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
    [[gnu::always_inline]] static inline void wrap_block(double* r, const periodic_axes& axes) {
        for (int a = 0; a < dim; ++a)
            if (axes.periodic[a]) r[a] = axes.wrapped(a, r[a]);
    }
    /// Particle i's prediction from its stored block into r (6 D values): P r, positions wrapped.
    template <int D, int dim>
    void predict_row(std::size_t i, const periodic_axes& axes, double* r) const {
        for (int k = 0; k < 6 * D; ++k) r[k] = block_[i * 6 * D + k];
        predict_block<D>(r);
        if (axes.any()) wrap_block<dim>(r, axes);
    }
    /// Position, velocity and angular velocity of a (predicted) block into the predicted arrays.
    template <class Space, class Predicted>
    [[gnu::always_inline]] static inline void store_predicted(Predicted& q, std::size_t i, const double* r, double inv_dt) {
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

    /// The prediction from the corrected block (first step, or after it was edited). The 2D
    /// pass predicts in place and from then on holds the prediction only (one block in memory).
    template <class Space, class Predicted>
    void predict_only(particle_set<Space>& p, Predicted& q, double inv_dt, const periodic_axes& axes,
                      [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        q.resize(p.size());
        const auto n = static_cast<std::ptrdiff_t>(p.size());
TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double r[6 * D];
            predict_row<D, Space::dim>(static_cast<std::size_t>(i), axes, r);
            store_predicted<Space>(q, static_cast<std::size_t>(i), r, inv_dt);
            if constexpr (uses_2d_pass<Space>)
                for (int k = 0; k < 6 * D; ++k) block_[i * 6 * D + k] = r[k];
        }
        if constexpr (uses_2d_pass<Space>) {
            predicted_block_.swap(block_);
            std::vector<double>().swap(block_);
            holds_prediction_ = true;
        }
    }

    /// The predicted arrays from the held prediction (after an edit or a restore).
    template <class Space, class Predicted>
    void fill_predicted(Predicted& q, double inv_dt, [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        const auto n = static_cast<std::ptrdiff_t>(predicted_block_.size() / (6 * D));
        q.resize(static_cast<std::size_t>(n));
        const double* pr = predicted_block_.data();
TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) store_predicted<Space>(q, static_cast<std::size_t>(i), pr + i * 6 * D, inv_dt);
    }

    /// Two doubles in one SSE2 register (GCC vector extension): the x and y values of one order.
    typedef double pair2 __attribute__((vector_size(16)));
    static pair2 load2(const double* a) {
        pair2 v;
        std::memcpy(&v, a, sizeof v);
        return v;
    }
    static void store2(double* a, pair2 v) { std::memcpy(a, &v, sizeof v); }
    /// predict_block on the six orders of one degree of freedom (T = double) or two (T = pair2);
    /// the same operations per value, so the same bits.
    template <class T>
    [[gnu::always_inline]] static inline void predict_orders(T* q) {
        q[0] += q[1] + q[2] + q[3] + q[4] + q[5];
        q[1] += 2.0 * q[2] + 3.0 * q[3] + 4.0 * q[4] + 5.0 * q[5];
        q[2] += 3.0 * q[3] + 6.0 * q[4] + 10.0 * q[5];
        q[3] += 4.0 * q[4] + 10.0 * q[5];
        q[4] += 5.0 * q[5];
    }
    template <class T>
    [[gnu::always_inline]] static inline void correct_orders(T* q, T delta) {
        const auto& c = Coefficients.c;
#pragma GCC unroll 6
        for (int k = 0; k < 6; ++k) q[k] += c[k] * delta;
    }
    /// wrap_block on a packed pair, in registers (going through memory stalls store forwarding).
    [[gnu::always_inline]] static inline void wrap_pair(pair2& x, const periodic_axes& axes) {
        double x0 = x[0], x1 = x[1];
        if (axes.periodic[0]) x0 = axes.wrapped(0, x0);
        if (axes.periodic[1]) x1 = axes.wrapped(1, x1);
        x = pair2{x0, x1};
    }

    /// Spaces whose fused pass is correct_and_predict_2d (and keeps predicted_block_).
    template <class Space>
    static constexpr bool uses_2d_pass =
        Space::dim == 2 && Space::rotation_dim == 1 && std::is_same_v<typename Space::angular, double>;

    /// correct_and_predict for 2D (x, y, angle): x and y packed in one register per order.
    template <class Space, class Predicted>
    void correct_and_predict_2d(particle_set<Space>& p, Predicted& q, double inv_dt, double half_dt2,
                                const periodic_axes& axes, [[maybe_unused]] int threads, std::size_t first_particle,
                                std::size_t last_particle) {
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
        double* next_block = predicted_block_.data();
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
            correct_orders(xy, delta_xy);
            correct_orders(a, delta_a);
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

    /// Corrector of this step (forces at the prediction), stored in the block and the particles,
    /// then the predictor of the next step from the corrected block, into the predicted arrays.
    /// Particles [first_particle, last_particle).
    template <class Space, class Predicted>
    void correct_and_predict(particle_set<Space>& p, Predicted& q, double inv_dt, double half_dt2,
                             const periodic_axes& axes, [[maybe_unused]] int threads, std::size_t first_particle,
                             std::size_t last_particle) {
        constexpr int D = Space::dof, dim = Space::dim;
        if (first_particle >= last_particle) return;
        if constexpr (uses_2d_pass<Space>) {
            return correct_and_predict_2d(p, q, inv_dt, half_dt2, axes, threads, first_particle, last_particle);
        }
        const flat_view<Space> fv(p);
        const auto first = static_cast<std::ptrdiff_t>(first_particle), n = static_cast<std::ptrdiff_t>(last_particle);
        double* block = block_.data();
        const double* inv_m = p.inverse_mass.data();
        const double* inv_i = p.inverse_inertia.data();
        const bool periodic = axes.any();
TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = first; i < n; ++i) {
            double* stored = block + i * 6 * D;
            double r[6 * D];
#pragma GCC unroll 18
            for (int k = 0; k < 6 * D; ++k) r[k] = stored[k];
            predict_block<D>(r);  // this step's prediction, as the forces saw it
            if (periodic) wrap_block<dim>(r, axes);
            correct_block<Space>(r, fv, i, inv_m, inv_i, half_dt2);
            if (periodic) wrap_block<dim>(r, axes);
#pragma GCC unroll 18
            for (int k = 0; k < 6 * D; ++k) stored[k] = r[k];
            store<Space>(fv, static_cast<std::size_t>(i), r, inv_dt);
            predict_block<D>(r);  // the next step's prediction
            if (periodic) wrap_block<dim>(r, axes);
            store_predicted<Space>(q, static_cast<std::size_t>(i), r, inv_dt);
        }
    }

    /// Prescribed degrees of freedom in the predicted arrays (as impose() does on the particles).
    template <class System, class Predicted>
    void impose_predicted(System& s, Predicted& q, double t) {
        constexpr int dim = System::space_type::dim;
        const auto& drv = s.driver();
        for (std::size_t k = 0; k < drv.constraint_count(); ++k) {
            const auto c = drv.constraint(k);
            const auto x = drv.kinematics(k, t);
            if (c.dof < dim) {
                q.position[c.particle][c.dof] = x[0];
                q.velocity[c.particle][c.dof] = x[1];
            } else {
                angular_component(q.angular_velocity[c.particle], c.dof - dim) = x[1];
            }
        }
    }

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

    /// Periodic axes: wrap positions and the Gear value r0 together.
    template <class Space>
    void wrap_all(particle_set<Space>& p, const periodic_axes& axes) {
        constexpr int D = Space::dof;
        for (std::size_t i = 0; i < p.size(); ++i) {
            axes.wrap(p.position[i]);
            for (int d = 0; d < Space::dim; ++d) block_[i * 6 * D + d] = p.position[i][d];
        }
    }

    /// Overwrites prescribed degrees of freedom with their exact scaled derivatives.
    /// With a held prediction, the imposed dof's column of it becomes P of the exact values (each
    /// dof's orders are predicted on their own, so this is what predicting the whole imposed
    /// block would give: the same bits as the two-pass form).
    template <class System>
    void impose(System& s, double t) {
        constexpr int D = System::space_type::dof, dim = System::space_type::dim;
        const auto& drv = s.driver();
        auto& p = s.particles();
        const auto axes = s.periodicity();
        double factor[6] = {1, dt_, dt_ * dt_ / 2, dt_ * dt_ * dt_ / 6, dt_ * dt_ * dt_ * dt_ / 24,
                            dt_ * dt_ * dt_ * dt_ * dt_ / 120};
        drive::impose(drv, p, t);
        for (std::size_t k = 0; k < drv.constraint_count(); ++k) {
            const auto c = drv.constraint(k);
            const auto x = drv.kinematics(k, t);
            double exact[6];
            for (int o = 0; o < 6; ++o) exact[o] = x[o] * factor[o];
            double* r = holds_prediction_ ? &predicted_block_[c.particle * 6 * D] : &block_[c.particle * 6 * D];
            if (holds_prediction_) {
                predict_orders(exact);
                if (c.dof < dim && axes.periodic[c.dof]) exact[0] = axes.wrapped(c.dof, exact[0]);
            }
            for (int o = 0; o < 6; ++o) r[o * D + c.dof] = exact[o];
        }
    }

    /// The corrected block from the held prediction, r = P^-1 (P r): (P^-1)_kj = (-1)^(j-k) C(j, k).
    /// Exact but for rounding (the step size changes, so no uninterrupted run to match bits with).
    void release_prediction(int D) {
        static constexpr double binomial[6][6] = {{1, 1, 1, 1, 1, 1},    {0, 1, 2, 3, 4, 5},   {0, 0, 1, 3, 6, 10},
                                                  {0, 0, 0, 1, 4, 10},   {0, 0, 0, 0, 1, 5},   {0, 0, 0, 0, 0, 1}};
        block_.assign(predicted_block_.size(), 0.0);
        const std::size_t n = predicted_block_.size() / (6 * D);
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < D; ++d)
                for (int k = 0; k < 6; ++k) {
                    double r = 0.0;
                    for (int j = 5; j >= k; --j)
                        r += ((j - k) % 2 ? -binomial[k][j] : binomial[k][j]) * predicted_block_[i * 6 * D + j * D + d];
                    block_[i * 6 * D + k * D + d] = r;
                }
        std::vector<double>().swap(predicted_block_);
        holds_prediction_ = false;
    }

    /// A new step size: order k of the held block scales with ratio^k.
    void rescale(double ratio, int D) {
        auto& block = state();
        const std::size_t n = block.size() / (6 * D);
        for (std::size_t i = 0; i < n; ++i) {
            double f = 1.0;
            for (int k = 1; k < 6; ++k) {
                f *= ratio;
                for (int d = 0; d < D; ++d) block[i * 6 * D + k * D + d] *= f;
            }
        }
    }

    /// The corrected block (empty once the 2D pass holds the prediction instead).
    std::vector<double> block_;
    /// The prediction of the coming step (fused 2D pass): the next pass starts from it; after the
    /// first pass it is the only block kept (holds_prediction_).
    std::vector<double> predicted_block_;
    double dt_ = 0.0;
    bool holds_prediction_ = false;
    bool predicted_ = false;  ///< the system's predicted arrays hold the prediction of the held block
};

}  // namespace talus::integrate
