#pragma once
/// \file
/// Driver concept.
///
/// ## Driver
/// A driver prescribes the motion of chosen degrees of freedom; every other degree of freedom is
/// integrated. Degree of freedom `dof` of a particle is `0 .. dim-1` for translation and
/// `dim ..` for rotation (2D: 2 is the rotation angle).
/// Associated types: `drive::constraint` (particle index, dof).
/// Valid expressions (`d` a driver, `cd` a const driver, `p` a `particle_set<space<2>>`, `k`
/// an index, `t` a time)
/// - `d.bind(p, t)`                     remembers reference positions at time t (called by `initialize`)
/// - `cd.constraint_count()` -> size_t
/// - `cd.constraint(k)` -> `constraint`
/// - `cd.kinematics(k, t)` -> `std::array<double, 6>`: value, and time derivatives 1..5 of the
///    prescribed coordinate at time t (integrators use as many as they need).
/// Models: `none`, `fixed`, `prescribed_velocity<Profile>` (`oscillating`: sinusoidal velocity;
/// `drag`: constant velocity after a smooth start).
///
/// ## VelocityProfile (the `Profile` of `prescribed_velocity<Profile>`)
/// The motion of one prescribed degree of freedom, relative to where it was when the driver was
/// bound. Stated as `drive::velocity_profile` in `drive/drivers.hpp`, beside its models.
/// Associated types: none.
/// Valid expressions (`p` a const profile, `t` a time [s])
/// - `p.derivatives(t)` -> `std::array<double, 6>`: the displacement since the start (element 0,
///    [m] or [rad]) and its time derivatives 1..5 at t (element 1 is the velocity).
/// Models: `sinusoid{amplitude, frequency, start_time}` (v = A sin(2 pi f (t - t0)), the paper's
/// intruder), `constant_velocity{velocity, start_time, ramp_time}` (a half-cosine start, then v).

#include <talus/core/particles.hpp>

#include <array>
#include <concepts>
#include <cstddef>

namespace talus::drive {

struct constraint {
    std::size_t particle;
    int dof;
};

template <class D>
concept driver = requires(D& d, const D& cd, const particle_set<space<2>>& p, std::size_t k, double t) {
    d.bind(p, t);
    { cd.constraint_count() } -> std::convertible_to<std::size_t>;
    { cd.constraint(k) } -> std::same_as<constraint>;
    { cd.kinematics(k, t) } -> std::same_as<std::array<double, 6>>;
};

}  // namespace talus::drive
