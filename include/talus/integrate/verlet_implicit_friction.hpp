#pragma once
// One header on purpose (over 400 lines): the step and its friction solve share buffers and invariants.
// Position Verlet for the smooth forces (gravity, normal contact forces) with the viscous-Coulomb
// tangential force taken implicitly: per contact the exact exponential relaxation of its slip,
// the contacts coupled by projected Gauss-Seidel. Stable at any tangential damping; why and how
// accurate: docs/model.md, "Implicit friction".

#include <talus/contact/concepts.hpp>
#include <talus/core/dof.hpp>
#include <talus/core/error.hpp>
#include <talus/core/exponential.hpp>
#include <talus/drive/impose.hpp>
#include <talus/integrate/concepts.hpp>

#include <algorithm>
#include <any>
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace talus::integrate {

/// What the solve did in the last step and over the run (for the programs' summaries).
struct friction_solve_statistics {
    std::uint64_t steps = 0;              ///< steps solved
    std::uint64_t sweeps = 0;             ///< Gauss-Seidel sweeps, all steps
    std::uint64_t unconverged_steps = 0;  ///< steps that stopped at max_sweeps
    std::uint64_t contacts = 0;           ///< contacts solved, all steps
    std::uint64_t updates = 0;            ///< contact updates in the sweeps, all steps (skipped ones not counted)
    unsigned last_sweeps = 0;
    unsigned most_sweeps = 0;
    double mean_sweeps() const noexcept {
        return steps ? static_cast<double>(sweeps) / static_cast<double>(steps) : 0.0;
    }
    /// Updates per contact and step: the sweeps' work in units of full sweeps.
    double mean_updates() const noexcept {
        return contacts ? static_cast<double>(updates) / static_cast<double>(contacts) : 0.0;
    }
};

/// Convergence of the per-step solve: it stops when no sweep changed any contact's slip by more
/// than `slip_tolerance` [m/s], or after `max_sweeps`. The default is a tenth of the speed of a disc
/// at the paper's rest criterion (1e-15 J: about 1e-6 m/s); its energy scale, 1e-17 J, is far
/// below that criterion.
struct friction_solve_settings {
    double slip_tolerance = 1e-7;
    unsigned max_sweeps = 200;
    void validate() const {
        if (!(slip_tolerance > 0.0) || !std::isfinite(slip_tolerance))
            throw invalid_parameter("slip tolerance", "must be positive and finite");
        if (max_sweeps < 1 || max_sweeps > 10000) throw invalid_parameter("max sweeps", "must lie in 1..10000");
    }
};

/// The integrator: position Verlet (drift-kick-drift) whose kick takes the tangential force
/// implicitly. A step from t to t + h (x, v, w the particles' state, a the last step's mean
/// acceleration):
///   x' = x + h/2 v;  angle += h/2 w                                        (drift)
///   F_s at x' and the predicted v + h/2 a          (evaluate_normal_forces: gravity, normal forces)
///   (v, w) <- (v + h F_s / m, w) + M^-1 B^T J                               (kick)
///   x = x' + h/2 v;  angle += h/2 w                                        (drift)
/// J_c, the tangential impulse of contact c, gives its slip the exact solution of its own viscous
/// relaxation over the step (the rest of the system's slip change held constant), capped at
/// h mu F_n,c; the geometry and the normal force are the mid-step's. Gauss-Seidel over the contacts
/// solves them together, from the last step's impulses extrapolated by their last change.
/// Prescribed degrees of freedom take their exact values and count as infinite mass in the solve. Requires a system
/// with evaluate_normal_forces() and contact_frames() (`simulation` in 2D) and an ImplicitTangentialLaw
/// (contact::viscous_coulomb). Observers see the forces of the mid-step (smooth plus J / h).
class verlet_implicit_friction {
public:
    static constexpr std::string_view name() { return "verlet-implicit-friction"; }
    /// Order of the smooth part (position Verlet); see docs/model.md for the friction's.
    static constexpr int order_value = 2;
    /// Stable for any damping rate lambda: the tangential part is L-stable.
    static constexpr double damping_stability_limit = 1e300;
    /// Contact models whose tangential law it solves (integrate::integrator_for).
    template <class Contact>
    static constexpr bool accepts_contact = contact::implicit_tangential_law<typename Contact::tangential>;

    friction_solve_settings& settings() noexcept { return settings_; }
    const friction_solve_settings& settings() const noexcept { return settings_; }
    const friction_solve_statistics& statistics() const noexcept { return stats_; }

    template <class System>
    void initialize(System& s, double t, double dt) {
        check_system<System>();
        settings_.validate();
        auto& p = s.particles();
        dt_ = dt;
        impose(s, t, true);
        bind_inverse_masses(s);
        // The first mid-step velocity is predicted from the explicit force at this state (which
        // observers see until the first step).
        s.evaluate_forces(t);
        acceleration_.resize(p.size());
        angular_acceleration_.resize(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
            acceleration_[i] = p.inverse_mass[i] * p.force[i];
            angular_acceleration_[i] = p.inverse_inertia[i] * p.torque[i];
        }
        warm_key_.clear();
        warm_impulse_.clear();
        warm_change_.clear();
        warm_pairs_ = 0;
    }

    template <class System>
    void step(System& s, double t, double h) {
        auto& p = s.particles();
        const std::size_t n = p.size();
        if (acceleration_.size() != n || inverse_mass_x_.size() != n) initialize(s, t, h);
        if (h != dt_) {
            // An impulse is h times a force: the warm start follows the step.
            for (double& j : warm_impulse_) j *= h / dt_;
            for (double& j : warm_change_) j *= h / dt_;
            dt_ = h;
        }
        const auto axes = s.periodicity();
        start_velocity_.resize(n);
        start_spin_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            start_velocity_[i] = p.velocity[i];
            start_spin_[i] = p.angular_velocity[i];
            p.position[i] += (0.5 * h) * p.velocity[i];
            p.angle[i] += 0.5 * h * p.angular_velocity[i];
            if (axes.any()) axes.wrap(p.position[i]);
            // The mid-step velocity the velocity-dependent normal force sees.
            p.velocity[i] += (0.5 * h) * acceleration_[i];
            p.angular_velocity[i] += 0.5 * h * angular_acceleration_[i];
        }
        impose(s, t + 0.5 * h, true);
        s.evaluate_normal_forces(t + 0.5 * h);
        for (std::size_t i = 0; i < n; ++i) {
            p.velocity[i] = start_velocity_[i] + (h * p.inverse_mass[i]) * p.force[i];
            p.angular_velocity[i] = start_spin_[i] + h * p.inverse_inertia[i] * p.torque[i];
        }
        impose(s, t + h, false);
        solve_friction(s, h);
        impose(s, t + h, false);
        const double inv_h = 1.0 / h;
        for (std::size_t i = 0; i < n; ++i) {
            acceleration_[i] = inv_h * (p.velocity[i] - start_velocity_[i]);
            angular_acceleration_[i] = inv_h * (p.angular_velocity[i] - start_spin_[i]);
            p.position[i] += (0.5 * h) * p.velocity[i];
            p.angle[i] += 0.5 * h * p.angular_velocity[i];
            if (axes.any()) axes.wrap(p.position[i]);
        }
        impose(s, t + h, true);
        s.end_step(t + h);
    }

    /// Checkpoint state: the last step's mean accelerations (the next mid-step prediction) and
    /// the impulses that warm-start the next solve (by contact key, so they survive any neighbour
    /// rebuild). Names are prefixed "integrator.verlet_if.".
    template <class Writer>
    void save_checkpoint(Writer& w) const {
        std::vector<double> accelerations;
        accelerations.reserve(3 * acceleration_.size());
        for (std::size_t i = 0; i < acceleration_.size(); ++i) {
            accelerations.push_back(acceleration_[i][0]);
            accelerations.push_back(acceleration_[i][1]);
            accelerations.push_back(angular_acceleration_[i]);
        }
        w.put("integrator.verlet_if.acceleration", accelerations);
        w.put("integrator.verlet_if.warm_key", warm_key_);
        w.put("integrator.verlet_if.warm_impulse", warm_impulse_);
        w.put("integrator.verlet_if.warm_change", warm_change_);
        w.put("integrator.verlet_if.warm_pairs", static_cast<std::uint64_t>(warm_pairs_));
        w.put("integrator.verlet_if.dt", dt_);
    }
    /// `dof_count`: particles x 3 (2D).
    template <class Reader>
    void load_checkpoint(const Reader& r, std::size_t dof_count) {
        const std::size_t particle_count = dof_count / 3;
        const auto accelerations =
            r.template get_vector<double>("integrator.verlet_if.acceleration", 3 * particle_count);
        acceleration_.resize(particle_count);
        angular_acceleration_.resize(particle_count);
        for (std::size_t i = 0; i < particle_count; ++i) {
            acceleration_[i] = {accelerations[3 * i], accelerations[3 * i + 1]};
            angular_acceleration_[i] = accelerations[3 * i + 2];
        }
        warm_key_ = r.template get_vector<std::uint64_t>("integrator.verlet_if.warm_key");
        warm_impulse_ = r.template get_vector<double>("integrator.verlet_if.warm_impulse", warm_key_.size());
        warm_change_ = r.template get_vector<double>("integrator.verlet_if.warm_change", warm_key_.size());
        warm_pairs_ = static_cast<std::size_t>(r.template get<std::uint64_t>("integrator.verlet_if.warm_pairs"));
        if (warm_pairs_ > warm_key_.size()) throw invalid_parameter("checkpoint", "inconsistent warm-start impulses");
        dt_ = r.template get<double>("integrator.verlet_if.dt");
    }

private:
    template <class System>
    static constexpr void check_system() {
        using law = typename System::contact_type::tangential;
        static_assert(contact::implicit_tangential_law<law>,
                      "verlet_implicit_friction: the tangential law must model contact::implicit_tangential_law "
                      "(a memoryless law with implicit_impulse, e.g. viscous_coulomb); use gear<> or odeint_rk4 "
                      "for laws with a tangential spring");
        static_assert(System::space_type::dim == 2, "verlet_implicit_friction: implemented for 2D spaces");
    }

    /// Inverse masses per degree of freedom, zero where the driver prescribes it.
    template <class System>
    void bind_inverse_masses(System& s) {
        const auto& p = s.particles();
        inverse_mass_x_.assign(p.inverse_mass.begin(), p.inverse_mass.end());
        inverse_mass_y_ = inverse_mass_x_;
        inverse_inertia_.assign(p.inverse_inertia.begin(), p.inverse_inertia.end());
        const auto& drv = s.driver();
        for (std::size_t k = 0; k < drv.constraint_count(); ++k) {
            const auto c = drv.constraint(k);
            if (c.dof == 0) inverse_mass_x_[c.particle] = 0.0;
            else if (c.dof == 1) inverse_mass_y_[c.particle] = 0.0;
            else inverse_inertia_[c.particle] = 0.0;
        }
    }

    /// The prescribed degrees of freedom at time t: velocities, and positions when `positions`.
    template <class System>
    static void impose(System& s, double t, bool positions) {
        drive::impose(s.driver(), s.particles(), t,
                      positions ? drive::imposed::coordinates_and_rates : drive::imposed::rates);
    }

    /// One particle as the solve sees it (one cache line): velocity and spin, and the inverse
    /// masses of its three degrees of freedom (zero where prescribed). A wall is a body at rest
    /// with zero inverse masses.
    struct alignas(64) solve_body {
        double vx, vy, w;
        double inverse_mass_x, inverse_mass_y, inverse_inertia;
    };
    /// One contact of the step, as the sweeps read it.
    template <class Relaxation>
    struct solve_contact {
        std::uint32_t i, j;  ///< j = the wall body for a wall
        double tx, ty, arm_i, arm_j;
        double slip_mass;  ///< k: slip change per unit impulse
        double impulse;
        Relaxation relaxation;
    };
    /// What the sweeps' skip test reads (compact: a sweep that skips most contacts stays in cache).
    struct contact_bodies {
        std::uint32_t i, j;
    };

    template <class System>
    void solve_friction(System& s, double h) {
        using law = typename System::contact_type::tangential;
        using record = solve_contact<typename law::relaxation>;
        auto& p = s.particles();
        const auto frames = s.contact_frames();
        const std::size_t n = p.size(), m = frames.size(), pairs = s.pair_frame_count();
        keys_.resize(m);
        impulse_.resize(m);
        change_.resize(m);
        bodies_.resize(n + 1);
        solve_body* b = bodies_.data();
        for (std::size_t i = 0; i < n; ++i)
            b[i] = {p.velocity[i][0],   p.velocity[i][1],   p.angular_velocity[i],
                    inverse_mass_x_[i], inverse_mass_y_[i], inverse_inertia_[i]};
        b[n] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
        const auto wall = static_cast<std::uint32_t>(n);
        auto& records = buffer<record>();
        records.resize(m);
        record* r = records.data();
        const double* v0 = start_velocity_.empty() ? nullptr : start_velocity_[0].data();
        const double* w0 = start_spin_.data();
        exponent_.resize(m);
        double* exponent = exponent_.data();
        start_slip_.resize(m);
        bodies_of_.resize(m);
        contact_bodies* pair_of = bodies_of_.data();
        // Per contact: its geometry, slip change per unit impulse and slip at the step's start; the
        // warm impulse, the last step's extrapolated by its last change (matched by key: both lists
        // are sorted by key within pairs and within walls), applied at once.
        std::size_t warm = 0, warm_end = warm_pairs_;
        for (std::size_t c = 0; c < m; ++c) {
            const auto& f = frames[c];
            if (c == pairs) warm = warm_pairs_, warm_end = warm_key_.size();
            const std::uint64_t key = f.key;
            keys_[c] = key;
            while (warm < warm_end && warm_key_[warm] < key) ++warm;
            const bool known = warm < warm_end && warm_key_[warm] == key;
            const double last = known ? warm_impulse_[warm] : 0.0;
            const double J = known ? last + warm_change_[warm] : 0.0;
            change_[c] = last;  // for now: the last impulse, made the change at the end
            const std::uint32_t i = f.i, j = c < pairs ? f.j : wall;
            solve_body &bi = b[i], &bj = b[j];
            const double tx = f.tangent_x, ty = f.tangent_y, ai = f.arm_i, aj = f.arm_j;
            const double k = tx * tx * (bi.inverse_mass_x + bj.inverse_mass_x) +
                             ty * ty * (bi.inverse_mass_y + bj.inverse_mass_y) + ai * ai * bi.inverse_inertia +
                             aj * aj * bj.inverse_inertia;
            double s0 = v0[2 * i] * tx + v0[2 * i + 1] * ty + w0[i] * ai;
            if (j != wall) s0 += -(v0[2 * j] * tx + v0[2 * j + 1] * ty) + w0[j] * aj;
            r[c] = {i, j, tx, ty, ai, aj, k, J, {}};
            start_slip_[c] = s0;
            pair_of[c] = {i, j};
            exponent[c] = h * law::relaxation_rate(f.tangential, k);
            if (J != 0.0) apply(b, r[c], J);
        }
        for (std::size_t c = 0; c < m; ++c) exponent[c] = exp_of_negative(exponent[c]);  // a loop that vectorises
        for (std::size_t c = 0; c < m; ++c)
            r[c].relaxation = law::relax(frames[c].tangential, frames[c].normal_force, r[c].slip_mass, h, exponent[c],
                                         start_slip_[c]);
        // Gauss-Seidel sweeps in contact order. The first visits every contact; later ones skip a
        // contact whose two bodies no update has changed by more than the tolerance since its own
        // last update (it still satisfies its equation to within it).
        moved_at_.assign(n + 1, 0);
        updated_at_.assign(m, 0);
        std::uint32_t* moved_at = moved_at_.data();
        std::uint32_t* updated_at = updated_at_.data();
        const double tolerance = settings_.slip_tolerance;
        std::uint32_t clock = 0;  // one tick an update: the sweeps allowed keep it below 2^32
        const auto sweeps_allowed = static_cast<unsigned>(
            std::min<std::uint64_t>(settings_.max_sweeps, 0xffffffffu / std::max<std::uint64_t>(m, 1)));
        unsigned sweep = 0;
        bool converged = m == 0;
        while (!converged && sweep < sweeps_allowed) {
            ++sweep;
            double largest = 0.0;
            for (std::size_t position = 0; position < m; ++position) {
                const std::size_t c = sweep_order(position, m);
                if (sweep > 1 && moved_at[pair_of[c].i] <= updated_at[c] && moved_at[pair_of[c].j] <= updated_at[c])
                    continue;
                updated_at[c] = ++clock;
                record& q = r[c];
                const solve_body &bi = b[q.i], &bj = b[q.j];
                const double slip = (bi.vx - bj.vx) * q.tx + (bi.vy - bj.vy) * q.ty + bi.w * q.arm_i + bj.w * q.arm_j;
                const double fresh = law::implicit_impulse(q.relaxation, slip - q.slip_mass * q.impulse);
                const double d = fresh - q.impulse;
                q.impulse = fresh;
                apply(b, q, d);  // also when d = 0: a branch here costs more than the six adds
                const double moved = std::abs(d) * q.slip_mass;
                largest = std::max(largest, moved);
                if (moved > tolerance) {
                    moved_at[q.i] = clock;
                    if (q.j != wall) moved_at[q.j] = clock;  // a wall never moves
                }
            }
            converged = largest <= tolerance;
        }
        const std::uint64_t updates = clock;
        ++stats_.steps;
        stats_.sweeps += sweep;
        stats_.contacts += m;
        stats_.updates += updates;
        stats_.last_sweeps = sweep;
        stats_.most_sweeps = std::max(stats_.most_sweeps, sweep);
        if (!converged) ++stats_.unconverged_steps;

        for (std::size_t i = 0; i < n; ++i) {
            p.velocity[i] = {b[i].vx, b[i].vy};
            p.angular_velocity[i] = b[i].w;
        }
        // The tangential forces J / h join the smooth ones for observers.
        double* force = p.force[0].data();
        double* torque = p.torque.data();
        const double inv_h = 1.0 / h;
        for (std::size_t c = 0; c < m; ++c) {
            const record& q = r[c];
            const double F = q.impulse * inv_h;
            impulse_[c] = q.impulse;
            change_[c] = q.impulse - change_[c];
            force[2 * q.i] += F * q.tx;
            force[2 * q.i + 1] += F * q.ty;
            torque[q.i] += F * q.arm_i;
            if (q.j != wall) {
                force[2 * q.j] -= F * q.tx;
                force[2 * q.j + 1] -= F * q.ty;
                torque[q.j] += F * q.arm_j;
            }
        }
        warm_key_.swap(keys_);
        warm_impulse_.swap(impulse_);
        warm_change_.swap(change_);
        warm_pairs_ = pairs;
    }

    /// The contact a sweep visits at `position`: four interleaved runs of the contact list
    /// (0, q, 2q, 3q, 1, q + 1, ...; q = m / 4, the rest at the end). Neighbouring contacts share a
    /// body (the list is sorted by the first body), so in list order each update waits for the last
    /// one's; four runs far apart rarely share one, and the core overlaps their updates.
    static std::size_t sweep_order(std::size_t position, std::size_t m) noexcept {
        const std::size_t quarter = m / 4;
        if (position >= 4 * quarter) return position;
        return (position & 3) * quarter + (position >> 2);
    }

    /// An impulse d along contact q's tangent: +d on i, -d on j.
    template <class Record>
    [[gnu::always_inline]] static void apply(solve_body* b, const Record& q, double d) {
        solve_body &bi = b[q.i], &bj = b[q.j];
        bi.vx += d * q.tx * bi.inverse_mass_x;
        bi.vy += d * q.ty * bi.inverse_mass_y;
        bi.w += d * q.arm_i * bi.inverse_inertia;
        bj.vx -= d * q.tx * bj.inverse_mass_x;
        bj.vy -= d * q.ty * bj.inverse_mass_y;
        bj.w += d * q.arm_j * bj.inverse_inertia;
    }

    friction_solve_settings settings_{};
    friction_solve_statistics stats_{};
    double dt_ = 0.0;
    std::vector<Eigen::Vector2d> acceleration_, start_velocity_;
    std::vector<double> angular_acceleration_, start_spin_;
    std::vector<double> inverse_mass_x_, inverse_mass_y_, inverse_inertia_;
    std::vector<std::uint64_t> keys_, warm_key_;
    std::vector<double> impulse_, warm_impulse_, change_, warm_change_, exponent_, start_slip_;
    std::vector<contact_bodies> bodies_of_;
    std::vector<std::uint32_t> moved_at_,
        updated_at_;  ///< the sweeps' clock: last change of a body, last update of a contact
    std::vector<solve_body> bodies_;
    std::any law_buffer_;  ///< std::vector<solve_contact<Law::relaxation>>, per contact of the step

    /// The per-contact buffer of the law's type (kept between steps: no allocation per step).
    template <class T>
    std::vector<T>& buffer() {
        if (auto* held = std::any_cast<std::vector<T>>(&law_buffer_)) return *held;
        return law_buffer_.emplace<std::vector<T>>();
    }
    std::size_t warm_pairs_ = 0;
};

}  // namespace talus::integrate
