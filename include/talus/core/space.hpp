#pragma once
// Spatial dimension as a type: vector types and the 2D/3D cross products used by contact laws.

#include <talus/core/concepts.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <type_traits>

namespace talus {

/// The space particles live in. `Dim` is 2 (discs in a plane) or 3 (spheres).
/// In 2D rotation is one scalar (anticlockwise positive); in 3D it is a 3-vector.
template <int Dim>
struct space {
    static_assert(Dim == 2 || Dim == 3, "talus::space<Dim>: Dim must be 2 or 3");
    static constexpr int dim = Dim;
    static constexpr int rotation_dim = Dim == 2 ? 1 : 3;
    /// Degrees of freedom per particle: translations plus rotations.
    static constexpr int dof = Dim + rotation_dim;
    using vector = Eigen::Matrix<double, Dim, 1>;
    using angular = std::conditional_t<Dim == 2, double, Eigen::Vector3d>;
};

using space2 = space<2>;
using space3 = space<3>;
static_assert(space_type<space2> && space_type<space3>);

/// w x r for an angular velocity w (scalar in 2D) and a position vector r.
inline Eigen::Vector2d cross(double w, const Eigen::Vector2d& r) {
    return {-w * r.y(), w * r.x()};
}
inline Eigen::Vector3d cross(const Eigen::Vector3d& w, const Eigen::Vector3d& r) {
    return w.cross(r);
}

/// a x b for two vectors: the scalar z-component in 2D.
inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() * b.y() - a.y() * b.x();
}

/// Zero of an angular quantity (double or 3-vector).
template <class Angular>
inline Angular angular_zero() {
    if constexpr (std::is_same_v<Angular, double>) {
        return 0.0;
    } else {
        return Angular::Zero();
    }
}

/// Component `c` of an angular quantity (only c == 0 exists in 2D).
inline double& angular_component(double& w, int) {
    return w;
}
inline double angular_component(const double& w, int) {
    return w;
}
inline double& angular_component(Eigen::Vector3d& w, int c) {
    return w[c];
}
inline double angular_component(const Eigen::Vector3d& w, int c) {
    return w[c];
}

/// Squared magnitude of an angular quantity.
inline double angular_squared_norm(double w) {
    return w * w;
}
inline double angular_squared_norm(const Eigen::Vector3d& w) {
    return w.squaredNorm();
}

}  // namespace talus
