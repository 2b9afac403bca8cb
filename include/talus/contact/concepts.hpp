#pragma once
/// \file
/// Contact-law concepts.
///
/// A contact force is split into a *normal law* and a *tangential law*; `contact::model<N, T>`
/// composes any normal law with any tangential law. Geometry (overlap, normal, relative
/// velocity) is computed by the simulation; the laws only map it to forces.
///
/// ## NormalLaw
/// Associated types
/// - `N::parameters`   per material pair coefficients set by the user (e.g. damping time `a`).
/// - `N::pair_cache`   per contact-pair constants computed once per neighbour-list build
///                     (e.g. the Hertz stiffness k, which depends on the two radii).
/// Valid expressions (`info` is a `contact::pair_info`, `c` a `pair_cache`, `d`, `r` doubles)
/// - `N::make_cache(info, params)` -> `pair_cache`
/// - `N::force(c, d, r)` -> `double`: normal force magnitude for overlap `d` > 0 growing at rate
///    `r` (m/s); never negative (the normal force is never attractive).
/// - `N::elastic_energy(c, d)` -> `double`: the stored elastic energy at overlap `d`.
/// Models: `hertz_viscoelastic`, `linear_spring_dashpot`.
///
/// ## TangentialLaw
/// Associated types
/// - `T::parameters`, `T::pair_cache` as above.
/// - `T::history<Vector>`   per-contact memory (an empty `no_history` for memoryless laws).
/// Constants
/// - `T::has_history`       `static constexpr bool` (a constant expression, not a type): false
///                          when `history` carries nothing, so the simulation stores none.
/// Valid expressions (`fn` normal force, `vt` tangential relative velocity of the contact point
/// of the first body with respect to the second, `n` unit normal from the first to the second,
/// `h` the committed history, `dt` time since it was committed, `h_out` the trial history)
/// - `T::make_cache(info, params)` -> `pair_cache`
/// - `T::force(c, fn, vt, n, h, dt, h_out)` -> `Vector`: tangential force on the first body.
/// Models: `viscous_coulomb`, `cundall_strack`.
///
/// ## ImplicitTangentialLaw (a TangentialLaw an implicit integrator can solve per contact)
/// Refines TangentialLaw for memoryless laws whose force depends only on the slip velocity and
/// under which a sticking contact alone relaxes its slip exponentially.
/// Associated types
/// - `T::relaxation`   what the law precomputes per contact and step.
/// Valid expressions (`c` a `pair_cache`, `fn` normal force, `k` the slip change per unit impulse,
/// `h` the step, `r` a `relaxation`, `s0` the slip at the start of the step, `s` the slip at its
/// end without the contact's own impulse; slips are speeds along the unit tangent)
/// - `T::relaxation_rate(c, k)` -> `double`: lambda [1/s], the contact's slip alone decays as exp(-lambda t)
/// - `T::relax(c, fn, k, h, exp(-lambda h), s0)` -> `T::relaxation`
/// - `T::implicit_impulse(r, s)` -> `double`: the contact's impulse J along the tangent over the
///    step, with |J| <= h times the law's sliding force.
/// Models: `viscous_coulomb`. Used by `integrate::verlet_implicit_friction`.

/// ## ContactModel (what `simulation` consumes)
/// Associated types
/// - `M::normal`, `M::tangential`   a NormalLaw and a TangentialLaw.
/// - `M::pair_parameters`           what the user sets per material pair (the `pair_table` entry).
/// - `M::pair_cache`                per contact-pair constants of both laws.
/// - `M::history<Vector>`           the tangential law's per-contact memory.
/// Constants
/// - `M::has_history`               `static constexpr bool`, the tangential law's.
/// Valid expressions (`info` a `contact::pair_info`, `p` a `pair_parameters`, `c` a `pair_cache`)
/// - `M::make_cache(info, p)` -> `pair_cache`: called once per pair and neighbour-list build,
///    and once per particle for its wall contacts.
/// - `c.normal` -> `M::normal::pair_cache`, `c.tangential` -> `M::tangential::pair_cache`: the
///    simulation passes these to the laws' `force` and `elastic_energy`.
/// Models: `model<N, T>` for every NormalLaw N and TangentialLaw T (`model.hpp`).

#include <talus/core/material.hpp>

#include <Eigen/Core>

#include <concepts>
#include <type_traits>

namespace talus::contact {

/// What a law may use to precompute per-pair constants.
struct pair_info {
    const material& first;
    const material& second;
    double effective_radius;  ///< r_i r_j / (r_i + r_j); the particle radius for a wall
    double effective_mass;    ///< m_i m_j / (m_i + m_j); the particle mass for a wall
};

/// Empty history for memoryless tangential laws.
struct no_history {};

template <class N>
concept normal_law = requires {
    typename N::parameters;
    typename N::pair_cache;
} && requires(const pair_info& info, const typename N::parameters& p, const typename N::pair_cache& c, double d) {
    { N::make_cache(info, p) } -> std::same_as<typename N::pair_cache>;
    { N::force(c, d, d) } -> std::convertible_to<double>;
    { N::elastic_energy(c, d) } -> std::convertible_to<double>;
};

template <class T>
concept tangential_law =
    requires {
        typename T::parameters;
        typename T::pair_cache;
        typename T::template history<Eigen::Vector2d>;
        { T::has_history } -> std::convertible_to<bool>;
        typename std::bool_constant<T::has_history>;  // a constant expression
    } && requires(const pair_info& info, const typename T::parameters& p, const typename T::pair_cache& c, double fn,
                  const Eigen::Vector2d& v, const typename T::template history<Eigen::Vector2d>& h,
                  typename T::template history<Eigen::Vector2d>& h_out, double dt) {
        { T::make_cache(info, p) } -> std::same_as<typename T::pair_cache>;
        { T::force(c, fn, v, v, h, dt, h_out) } -> std::convertible_to<Eigen::Vector2d>;
    };

/// A tangential law an implicit integrator can solve contact by contact (ImplicitTangentialLaw).
template <class T>
concept implicit_tangential_law =
    tangential_law<T> && !T::has_history && requires(const typename T::pair_cache& c, double x) {
        { T::relaxation_rate(c, x) } -> std::convertible_to<double>;
        { T::relax(c, x, x, x, x, x) } -> std::same_as<typename T::relaxation>;
        { T::implicit_impulse(T::relax(c, x, x, x, x, x), x) } -> std::convertible_to<double>;
    };

/// A composed contact model: what the simulation consumes (ContactModel above).
template <class M>
concept contact_model =
    requires {
        typename M::normal;
        typename M::tangential;
        typename M::pair_parameters;
        typename M::pair_cache;
        typename M::template history<Eigen::Vector2d>;
        { M::has_history } -> std::convertible_to<bool>;
        typename std::bool_constant<M::has_history>;  // a constant expression
    } &&
    requires(const pair_info& info, const typename M::pair_parameters& p) {
        { M::make_cache(info, p) } -> std::same_as<typename M::pair_cache>;
    } && normal_law<typename M::normal> && tangential_law<typename M::tangential> &&
    requires(const typename M::pair_cache& c) {
        { c.normal } -> std::convertible_to<typename M::normal::pair_cache>;
        { c.tangential } -> std::convertible_to<typename M::tangential::pair_cache>;
    };

}  // namespace talus::contact
