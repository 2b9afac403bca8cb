#pragma once
// Particle quantities as 3-vectors for file formats that are always 3D (VTK, LAMMPS dumps):
// a 2D vector gets z = 0, a 2D spin w becomes (0, 0, w).

#include <Eigen/Core>

namespace talus::io::detail {

inline Eigen::Vector3d as_3d(const Eigen::Vector2d& v) {
    return {v.x(), v.y(), 0.0};
}
inline Eigen::Vector3d as_3d(const Eigen::Vector3d& v) {
    return v;
}
inline Eigen::Vector3d as_3d(double spin) {
    return {0.0, 0.0, spin};
}

}  // namespace talus::io::detail
