#pragma once
// Axis-aligned containers: flat walls on chosen faces, optionally periodic axes.

#include <talus/boundary/concepts.hpp>
#include <talus/core/error.hpp>

#include <array>
#include <string>

namespace talus::boundary {

/// How one face of the box behaves.
enum class face { open, wall };

/// The general axis-aligned box. Wall slot of face (axis a, side s) is 2 a + s, s = 0 lower, 1 upper.
/// A periodic axis has no walls on that axis.
class box {
public:
    box() = default;
    /// `lower`/`upper`: the box corners [m]; `faces[a][s]`: wall or open; `periodic[a]`.
    box(std::array<double, 3> lower, std::array<double, 3> upper, std::array<std::array<face, 2>, 3> faces,
        std::array<bool, 3> periodic = {false, false, false}, std::uint16_t wall_material = 0)
        : lower_(lower), upper_(upper), faces_(faces), wall_material_(wall_material) {
        for (int a = 0; a < 3; ++a) {
            axes_.periodic[a] = periodic[a];
            axes_.lower[a] = lower[a];
            axes_.length[a] = upper[a] - lower[a];
            if (periodic[a] || faces[a][0] == face::wall || faces[a][1] == face::wall) {
                if (!(upper[a] > lower[a]))
                    throw invalid_parameter("box axis " + std::to_string(a), "upper bound must exceed lower bound");
            }
            if (periodic[a]) faces_[a] = {face::open, face::open};
        }
    }

    std::size_t wall_count() const noexcept { return 6; }
    periodic_axes periodicity() const noexcept { return axes_; }
    std::uint16_t wall_material() const noexcept { return wall_material_; }
    void set_wall_material(std::uint16_t m) noexcept { wall_material_ = m; }
    double lower(int a) const { return lower_[a]; }
    double upper(int a) const { return upper_[a]; }
    face face_of(int a, int side) const { return faces_[a][side]; }

    template <class Vector, class F>
    void for_each_wall_contact(const Vector& x, double r, F&& f) const {
        constexpr int D = Vector::RowsAtCompileTime;
        for (int a = 0; a < D; ++a) {
            if (faces_[a][0] == face::wall) {
                const double overlap = r - (x[a] - lower_[a]);
                if (overlap > 0.0) f(std::size_t(2 * a), overlap, Vector(-Vector::Unit(a)));
            }
            if (faces_[a][1] == face::wall) {
                const double overlap = r - (upper_[a] - x[a]);
                if (overlap > 0.0) f(std::size_t(2 * a + 1), overlap, Vector(Vector::Unit(a)));
            }
        }
    }

private:
    std::array<double, 3> lower_{0, 0, 0};
    std::array<double, 3> upper_{0, 0, 0};
    std::array<std::array<face, 2>, 3> faces_{
        {{face::open, face::open}, {face::open, face::open}, {face::open, face::open}}};
    periodic_axes axes_{};
    std::uint16_t wall_material_ = 0;
};

/// The paper's container: a floor at y = floor and side walls at x = left and x = right; open top.
/// (In 3D the z faces are walls at [0, depth] when depth > 0.)
class box_walls : public box {
public:
    box_walls() = default;
    box_walls(double left, double right, double floor, std::uint16_t wall_material = 0, double depth = 0.0)
        : box({left, floor, 0.0}, {right, floor + 1.0, depth},
              {{{face::wall, face::wall},
                {face::wall, face::open},
                {depth > 0 ? face::wall : face::open, depth > 0 ? face::wall : face::open}}},
              {false, false, false}, wall_material) {}
};

/// Periodic in x over [left, right), a floor at y = floor, open top.
class periodic_x : public box {
public:
    periodic_x() = default;
    periodic_x(double left, double right, double floor, std::uint16_t wall_material = 0)
        : box({left, floor, 0.0}, {right, floor + 1.0, 0.0},
              {{{face::open, face::open}, {face::wall, face::open}, {face::open, face::open}}}, {true, false, false},
              wall_material) {}
};

/// No walls, no periodicity: free particles (collision tests).
class open : public box {
public:
    open() = default;
};

}  // namespace talus::boundary
