#pragma once
/// \file
/// Space concept.
///
/// ## Space
/// The space particles live in: its dimension and the types of positions and rotations. Every
/// other policy and `particle_set<Space>` read these members.
/// Associated types
/// - `S::vector`         a position, velocity or force: `Eigen::Matrix<double, S::dim, 1>`.
/// - `S::angular`        an angle, angular velocity or torque: `double` in 2D (anticlockwise
///                       positive), `Eigen::Vector3d` in 3D.
/// Constants (`static constexpr int`, usable in constant expressions)
/// - `S::dim`            2 (discs in a plane) or 3 (spheres).
/// - `S::rotation_dim`   rotational degrees of freedom per particle: 1 in 2D, 3 in 3D.
/// - `S::dof`            degrees of freedom per particle, `S::dim + S::rotation_dim`.
/// Valid expressions: none beyond the above (the vector algebra is Eigen's).
/// Models: `space<2>` (`space2`), `space<3>` (`space3`), in `core/space.hpp`.

#include <Eigen/Core>

#include <concepts>
#include <type_traits>

namespace talus {

template <class S>
concept space_type =
    requires {
        typename S::vector;
        typename S::angular;
        typename std::integral_constant<int, S::dim>;
        typename std::integral_constant<int, S::rotation_dim>;
        typename std::integral_constant<int, S::dof>;
    } && (S::dim == 2 || S::dim == 3) && S::rotation_dim == (S::dim == 2 ? 1 : 3) &&
    S::dof == S::dim + S::rotation_dim && std::same_as<typename S::vector, Eigen::Matrix<double, S::dim, 1>> &&
    std::same_as<typename S::angular, std::conditional_t<S::dim == 2, double, Eigen::Vector3d>>;

}  // namespace talus
