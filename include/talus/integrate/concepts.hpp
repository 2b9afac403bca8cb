#pragma once
/// \file
/// Integrator concept and the system interface integrators drive.
///
/// ## DemSystem (what an integrator may call; `simulation` models it)
/// - `s.particles()` -> `particle_set<Space>&`      state read and written by the integrator
/// - `s.evaluate_forces(t)`                         forces and torques (gravity included) at the
///                                                  current positions and velocities, time t
/// - `s.end_step(t)`                                the step to time t is complete: contact
///                                                  history from the last evaluation is committed
/// - `s.driver()` -> a `drive::driver`              prescribed degrees of freedom
/// - `s.periodicity()` -> `periodic_axes`           positions are wrapped on periodic axes
/// Optional (a predictor-corrector uses them to fuse its corrector with the next predictor):
/// - `s.predicted()` -> `predicted_kinematics<Space>&`  arrays the integrator fills
/// - `s.evaluate_predicted_forces(t)`                 as evaluate_forces(t), at the kinematics in
///                                                    predicted() instead of the particles' state
/// - `s.evaluate_predicted_forces(t, pass)`           the same, then `pass(first, last, threads)`
///                                                    on particle ranges whose forces are complete
/// - `s.next_predicted()` -> `predicted_kinematics<Space>&`  where `pass` writes the next step's
///                                                    prediction; the system makes it predicted()
///                                                    after the pass (a spare buffer, so a range's
///                                                    pass need not wait for the others' reads)
///
/// For an integrator that solves the tangential force itself (verlet_implicit_friction; 2D):
/// - `s.evaluate_normal_forces(t)`                  as evaluate_forces(t) without the tangential
///                                                  force; the touching contacts go to
/// - `s.contact_frames()` -> span of frames         (i, j or the wall, a key that names the contact
///                                                  from step to step, unit tangent, arms, normal
///                                                  force, the tangential law's pair cache)
/// - `s.pair_frame_count()`                         the first that many are pairs, the rest walls
///
/// ## Integrator
/// Associated types: none.
/// Requirements on the type: `std::default_initializable` (`simulation`'s constructors take no
/// integrator: it holds one built as `I{}`, whose state `initialize` sets up).
/// Valid expressions (`i` an integrator, `s` a DemSystem, `t`, `dt` times)
/// - `i.initialize(s, t, dt)`  prepares internal state from the particles at time t (forces
///                             are evaluated here); called again after the user edits the state
/// - `i.step(s, t, dt)`        advances from t to t + dt, ending with `s.end_step(t + dt)` and
///                             the particles holding the state at t + dt
/// - `I::name()` -> `std::string_view`
/// Optional facts, each read where it is used (an integrator without one lacks only that use):
/// - `I::template accepts_contact<C>` (a `bool` constant): whether it can step systems with
///   contact model C (an integrator that solves the tangential force itself needs a law it can
///   solve); `simulation` requires `integrator_for<I, C>`, so a mismatch is reported at the alias.
/// - `I::order_value`: the method's order (Boost.Odeint's name).
/// - `I::damping_stability_limit` (a `double`): the largest stable lambda dt for x'' = -lambda x'
///   (theory::assess_time_step warns beyond it; without it the limit is "not known").
/// - `i.save_checkpoint(writer)`, `i.load_checkpoint(reader, dof_count)`: its state between steps
///   (io::checkpointable_integrator; save_checkpoint and load_checkpoint compile only with them).
/// Models: `gear<>` (6-value Gear predictor-corrector), `odeint_first_order<Stepper>`
/// (`odeint_rk4`), `odeint_second_order<Stepper>` (`odeint_velocity_verlet`),
/// `verlet_implicit_friction` (position Verlet, tangential force implicit; accepts models whose
/// tangential law is a contact::implicit_tangential_law).

#include <talus/core/particles.hpp>
#include <talus/core/periodic.hpp>
#include <talus/drive/concepts.hpp>

#include <concepts>
#include <string_view>
#include <vector>

namespace talus::integrate {

/// Positions, velocities and angular velocities at which an integrator asks for forces while the
/// particles keep the state of the last completed step (observers never see predicted values).
template <class Space>
struct predicted_kinematics {
    std::vector<typename Space::vector> position;
    std::vector<typename Space::vector> velocity;
    std::vector<typename Space::angular> angular_velocity;
    void resize(std::size_t n) {
        position.resize(n);
        velocity.resize(n);
        angular_velocity.resize(n);
    }
};

/// A declaration-only DemSystem: states the concept; never instantiated.
struct system_archetype {
    using space_type = space<2>;
    particle_set<space<2>>& particles();
    void evaluate_forces(double t);
    void end_step(double t);
    struct driver_archetype {
        std::size_t constraint_count() const;
        drive::constraint constraint(std::size_t) const;
        std::array<double, 6> kinematics(std::size_t, double) const;
    };
    const driver_archetype& driver() const;
    periodic_axes periodicity() const;
};

template <class I>
concept integrator = std::default_initializable<I> && requires(I& i, system_archetype& s, double t) {
    i.initialize(s, t, t);
    i.step(s, t, t);
    { I::name() } -> std::convertible_to<std::string_view>;
};

/// An integrator that can step systems with contact model C (see `accepts_contact` above).
template <class I, class C>
concept integrator_for =
    integrator<I> && (!requires { I::template accepts_contact<C>; } || I::template accepts_contact<C>);

}  // namespace talus::integrate
