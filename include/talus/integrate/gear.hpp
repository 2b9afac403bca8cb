#pragma once
// Gear predictor-corrector, 6 values (5th order), for second-order equations of motion.
// Coefficients and the measured convergence order: docs/model.md. The arithmetic on one particle's
// block (predictor, corrector, the packed 2D pass): gear_block.hpp.

#include <talus/core/dof.hpp>
#include <talus/core/parallel.hpp>
#include <talus/drive/impose.hpp>
#include <talus/integrate/concepts.hpp>
#include <talus/integrate/gear_block.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace talus::integrate {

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
        if constexpr (requires {
                          s.predicted();
                          s.evaluate_predicted_forces(t);
                      }) {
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
                throw std::logic_error(
                    "gear: holds the fused 2D pass's prediction; a system without predicted() cannot continue from it");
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
    /// does not store them (nothing reads them again: memory traffic saved, docs/performance.md);
    /// the prediction continues the run bit for bit, which is why checkpoints save whichever is held.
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
        else state() = r.template get_vector<double>("integrator.gear_state", dof_count * 6);
    }

private:
    using ops = detail::gear_ops;  // the per-particle arithmetic (gear_block.hpp)

    template <class Space>
    void predict(particle_set<Space>& p, double inv_dt, const periodic_axes& axes, [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        const ops::flat_view<Space> fv(p);
        const auto n = static_cast<std::ptrdiff_t>(p.size());
        double* block = block_.data();
        TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double* r = block + i * 6 * D;
            ops::predict<D>(r);
            ops::store<Space>(fv, i, r, inv_dt);
        }
        if (axes.any()) wrap_all(p, axes);
    }

    template <class Space>
    void correct(particle_set<Space>& p, double inv_dt, double half_dt2, const periodic_axes& axes,
                 [[maybe_unused]] int threads) {
        constexpr int D = Space::dof;
        const ops::flat_view<Space> fv(p);
        const auto n = static_cast<std::ptrdiff_t>(p.size());
        double* block = block_.data();
        const double* inv_m = p.inverse_mass.data();
        const double* inv_i = p.inverse_inertia.data();
        TALUS_PARALLEL_FOR(threads)
        for (std::ptrdiff_t i = 0; i < n; ++i) {
            double* r = block + i * 6 * D;
            ops::correct<Coefficients, Space>(r, fv, i, inv_m, inv_i, half_dt2);
            ops::store<Space>(fv, i, r, inv_dt);
        }
        if (axes.any()) wrap_all(p, axes);
    }

    /// Particle i's prediction from its stored block into r (6 D values): P r, positions wrapped.
    template <int D, int dim>
    void predict_row(std::size_t i, const periodic_axes& axes, double* r) const {
        for (int k = 0; k < 6 * D; ++k) r[k] = block_[i * 6 * D + k];
        ops::predict<D>(r);
        if (axes.any()) ops::wrap<dim>(r, axes);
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
            ops::store_predicted<Space>(q, static_cast<std::size_t>(i), r, inv_dt);
            if constexpr (ops::uses_2d_pass<Space>)
                for (int k = 0; k < 6 * D; ++k) block_[i * 6 * D + k] = r[k];
        }
        if constexpr (ops::uses_2d_pass<Space>) {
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
        for (std::ptrdiff_t i = 0; i < n; ++i)
            ops::store_predicted<Space>(q, static_cast<std::size_t>(i), pr + i * 6 * D, inv_dt);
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
        if constexpr (ops::uses_2d_pass<Space>) {
            return ops::correct_and_predict_2d<Coefficients>(p, q, predicted_block_.data(), inv_dt, half_dt2, axes,
                                                             threads, first_particle, last_particle);
        }
        const ops::flat_view<Space> fv(p);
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
            ops::predict<D>(r);  // this step's prediction, as the forces saw it
            if (periodic) ops::wrap<dim>(r, axes);
            ops::correct<Coefficients, Space>(r, fv, i, inv_m, inv_i, half_dt2);
            if (periodic) ops::wrap<dim>(r, axes);
#pragma GCC unroll 18
            for (int k = 0; k < 6 * D; ++k) stored[k] = r[k];
            ops::store<Space>(fv, static_cast<std::size_t>(i), r, inv_dt);
            ops::predict<D>(r);  // the next step's prediction
            if (periodic) ops::wrap<dim>(r, axes);
            ops::store_predicted<Space>(q, static_cast<std::size_t>(i), r, inv_dt);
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
        double factor[6] = {
            1, dt_, dt_ * dt_ / 2, dt_ * dt_ * dt_ / 6, dt_ * dt_ * dt_ * dt_ / 24, dt_ * dt_ * dt_ * dt_ * dt_ / 120};
        drive::impose(drv, p, t);
        for (std::size_t k = 0; k < drv.constraint_count(); ++k) {
            const auto c = drv.constraint(k);
            const auto x = drv.kinematics(k, t);
            double exact[6];
            for (int o = 0; o < 6; ++o) exact[o] = x[o] * factor[o];
            double* r = holds_prediction_ ? &predicted_block_[c.particle * 6 * D] : &block_[c.particle * 6 * D];
            if (holds_prediction_) {
                ops::predict_orders(exact);
                if (c.dof < dim && axes.periodic[c.dof]) exact[0] = axes.wrapped(c.dof, exact[0]);
            }
            for (int o = 0; o < 6; ++o) r[o * D + c.dof] = exact[o];
        }
    }

    /// The corrected block from the held prediction, r = P^-1 (P r): (P^-1)_kj = (-1)^(j-k) C(j, k).
    /// Exact but for rounding (the step size changes, so no uninterrupted run to match bits with).
    void release_prediction(int D) {
        static constexpr double binomial[6][6] = {{1, 1, 1, 1, 1, 1},  {0, 1, 2, 3, 4, 5}, {0, 0, 1, 3, 6, 10},
                                                  {0, 0, 0, 1, 4, 10}, {0, 0, 0, 0, 1, 5}, {0, 0, 0, 0, 0, 1}};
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
