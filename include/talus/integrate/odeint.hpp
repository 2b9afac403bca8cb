#pragma once
// Adaptors that run a DEM system with Boost.Odeint steppers, so the integrator is one template
// argument. The state is flat: coordinates q (N x dof) then rates (N x dof).

#include <talus/core/dof.hpp>
#include <talus/drive/impose.hpp>
#include <talus/integrate/concepts.hpp>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <boost/numeric/odeint/stepper/velocity_verlet.hpp>

#include <string_view>
#include <utility>
#include <vector>

namespace talus::integrate {

using odeint_state = std::vector<double>;

namespace detail {

template <class System>
void write_state(System& s, const double* q, const double* v, double t) {
    constexpr int D = System::space_type::dof;
    auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < D; ++d) {
            coordinate(p, i, d) = q[i * D + d];
            rate(p, i, d) = v[i * D + d];
        }
    drive::impose(s.driver(), p, t);
}

template <class System>
void read_state(System& s, double* q, double* v) {
    constexpr int D = System::space_type::dof;
    auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < D; ++d) {
            q[i * D + d] = coordinate(p, i, d);
            v[i * D + d] = rate(p, i, d);
        }
}

template <class System>
void read_rates(System& s, double* v) {
    constexpr int D = System::space_type::dof;
    auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < D; ++d) v[i * D + d] = rate(p, i, d);
}

/// Accelerations at the particles' current state; prescribed dofs get the driver's.
template <class System>
void read_acceleration(System& s, double* a, double t) {
    constexpr int D = System::space_type::dof;
    auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < D; ++d) a[i * D + d] = acceleration(p, i, d);
    const auto& drv = s.driver();
    for (std::size_t k = 0; k < drv.constraint_count(); ++k) {
        const auto c = drv.constraint(k);
        a[c.particle * D + c.dof] = drv.kinematics(k, t)[2];
    }
}

template <class System>
void wrap_state(System& s, double* q) {
    constexpr int D = System::space_type::dof;
    const auto axes = s.periodicity();
    if (!axes.any()) return;
    auto& p = s.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        axes.wrap(p.position[i]);
        for (int d = 0; d < System::space_type::dim; ++d) q[i * D + d] = p.position[i][d];
    }
}

}  // namespace detail

/// What the adaptors know of a Boost.Odeint stepper beyond its own `order_value`: the largest stable
/// lambda dt for x'' = -lambda x' (`damping_stability_limit`, measured in integrate/test_gear.cpp) and
/// whether it keeps nothing from one step to the next (`stateless`: then a checkpoint needs none
/// of its state). Specialize for another stepper; without it, the time-step check reports the
/// limit as not known and the adaptor has no checkpoint support.
template <class Stepper>
struct stepper_facts {};
template <>
struct stepper_facts<boost::numeric::odeint::runge_kutta4<odeint_state>> {
    static constexpr double damping_stability_limit = 2.785;
    static constexpr bool stateless = true;
};
/// It keeps the last acceleration (evaluated with the old velocity) inside, out of the adaptor's reach.
template <>
struct stepper_facts<boost::numeric::odeint::velocity_verlet<odeint_state>> {
    static constexpr double damping_stability_limit = 2.0;
    static constexpr bool stateless = false;
};

namespace detail {
/// What both adaptors state of their stepper: its facts, its order and, for a stateless stepper,
/// a checkpoint state of nothing (initialize reads the state vector from the particles, which is
/// what the uninterrupted run holds after its step).
template <class Stepper>
struct odeint_adaptor_facts : stepper_facts<Stepper> {
    static constexpr unsigned short order_value = Stepper::order_value;
    template <class Writer>
        requires(stepper_facts<Stepper>::stateless)
    void save_checkpoint(Writer&) const {}
    template <class Reader>
        requires(stepper_facts<Stepper>::stateless)
    void load_checkpoint(const Reader&, std::size_t) {}
};
}  // namespace detail

/// Any odeint stepper for first-order systems dx/dt = f(x, t) on `std::vector<double>`:
/// x = (q, v), f = (v, a(q, v, t)).
template <class Stepper>
class odeint_first_order : public detail::odeint_adaptor_facts<Stepper> {
public:
    static constexpr std::string_view name() { return "odeint_first_order"; }

    template <class System>
    void initialize(System& s, double t, double) {
        const std::size_t n = s.particles().size() * System::space_type::dof;
        x_.assign(2 * n, 0.0);
        detail::read_state(s, x_.data(), x_.data() + n);
        s.evaluate_forces(t);
    }

    template <class System>
    void step(System& s, double t, double dt) {
        const std::size_t n = s.particles().size() * System::space_type::dof;
        if (x_.size() != 2 * n) initialize(s, t, dt);
        auto rhs = [&s, n](const odeint_state& x, odeint_state& dxdt, double time) {
            detail::write_state(s, x.data(), x.data() + n, time);
            s.evaluate_forces(time);
            detail::read_rates(s, dxdt.data());  // dq/dt = v, prescribed dofs included
            detail::read_acceleration(s, dxdt.data() + n, time);
        };
        stepper_.do_step(rhs, x_, t, dt);
        detail::write_state(s, x_.data(), x_.data() + n, t + dt);
        detail::read_state(s, x_.data(), x_.data() + n);  // keep prescribed dofs exact
        detail::wrap_state(s, x_.data());
        s.end_step(t + dt);
    }

private:
    Stepper stepper_{};
    odeint_state x_;
};

/// Odeint steppers for second-order systems in the (q, v) / a(q, v, t) form, such as
/// `velocity_verlet`. Note that odeint's velocity Verlet evaluates velocity-dependent forces
/// with the start-of-step velocity, which makes it first order for the dissipative terms.
template <class Stepper>
class odeint_second_order : public detail::odeint_adaptor_facts<Stepper> {
public:
    static constexpr std::string_view name() { return "odeint_second_order"; }

    template <class System>
    void initialize(System& s, double t, double) {
        const std::size_t n = s.particles().size() * System::space_type::dof;
        q_.assign(n, 0.0);
        v_.assign(n, 0.0);
        detail::read_state(s, q_.data(), v_.data());
        stepper_.reset();
        s.evaluate_forces(t);
    }

    template <class System>
    void step(System& s, double t, double dt) {
        const std::size_t n = s.particles().size() * System::space_type::dof;
        if (q_.size() != n) initialize(s, t, dt);
        auto rhs = [&s](const odeint_state& q, const odeint_state& v, odeint_state& a, double time) {
            detail::write_state(s, q.data(), v.data(), time);
            s.evaluate_forces(time);
            detail::read_acceleration(s, a.data(), time);
        };
        auto state = std::make_pair(std::ref(q_), std::ref(v_));
        stepper_.do_step(rhs, state, t, dt);
        detail::write_state(s, q_.data(), v_.data(), t + dt);
        // Keep prescribed dofs exact in the stepper's own state as well.
        detail::read_state(s, q_.data(), v_.data());
        detail::wrap_state(s, q_.data());
        s.end_step(t + dt);
    }

private:
    Stepper stepper_{};
    odeint_state q_;
    odeint_state v_;
};

using odeint_rk4 = odeint_first_order<boost::numeric::odeint::runge_kutta4<odeint_state>>;
using odeint_velocity_verlet = odeint_second_order<boost::numeric::odeint::velocity_verlet<odeint_state>>;

}  // namespace talus::integrate
