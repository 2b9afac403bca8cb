#pragma once
// Structure-of-arrays particle storage: the state every policy reads and writes.

#include <talus/core/error.hpp>
#include <talus/core/space.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace talus {

/// How mass and moment of inertia follow from radius and density.
/// `sphere`: a sphere confined to the plane (m = 4/3 pi r^3 rho, I = 2/5 m r^2), the paper's choice.
/// `disc`: a true disc of thickness t (m = pi r^2 t rho, I = 1/2 m r^2).
enum class body { sphere, disc };

struct body_model {
    body shape = body::sphere;
    double disc_thickness = 0.01;  ///< only for body::disc [m]

    double mass(double radius, double density) const {
        return shape == body::sphere ? 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density
                                     : std::numbers::pi * radius * radius * disc_thickness * density;
    }
    double inertia(double mass, double radius) const {
        return (shape == body::sphere ? 0.4 : 0.5) * mass * radius * radius;
    }
};

/// Particles as parallel arrays. Index i is the storage slot; `id[i]` is the stable identity.
template <class Space>
struct particle_set {
    using space_type = Space;
    using vector = typename Space::vector;
    using angular = typename Space::angular;

    std::vector<vector> position;
    std::vector<vector> velocity;
    std::vector<angular> angle;             ///< integrated rotation (2D: the angle, anticlockwise)
    std::vector<angular> angular_velocity;  ///< anticlockwise positive in 2D
    std::vector<vector> force;
    std::vector<angular> torque;
    std::vector<double> radius;
    std::vector<double> mass;
    std::vector<double> inverse_mass;
    std::vector<double> inverse_inertia;
    std::vector<std::uint16_t> material;
    std::vector<std::uint32_t> id;

    std::size_t size() const noexcept { return position.size(); }
    bool empty() const noexcept { return position.empty(); }

    void reserve(std::size_t n) {
        for_each_array([n](auto& a) { a.reserve(n); });
    }

    /// Appends a particle at rest; returns its index.
    std::size_t add(const vector& x, double radius_, double mass_, double inertia_, std::uint16_t material_,
                    const vector& v = vector::Zero()) {
        require_positive("radius", radius_);
        require_positive("mass", mass_);
        require_positive("inertia", inertia_);
        position.push_back(x);
        velocity.push_back(v);
        angle.push_back(angular_zero<angular>());
        angular_velocity.push_back(angular_zero<angular>());
        force.push_back(vector::Zero());
        torque.push_back(angular_zero<angular>());
        radius.push_back(radius_);
        mass.push_back(mass_);
        inverse_mass.push_back(1.0 / mass_);
        inverse_inertia.push_back(1.0 / inertia_);
        material.push_back(material_);
        id.push_back(static_cast<std::uint32_t>(id.size()));
        return position.size() - 1;
    }

    /// Appends a particle whose mass and inertia follow from its radius, density and body model.
    std::size_t add(const vector& x, double radius_, double density, std::uint16_t material_, const body_model& b,
                    const vector& v = vector::Zero()) {
        require_positive("density", density);
        const double m = b.mass(radius_, density);
        return add(x, radius_, m, b.inertia(m, radius_), material_, v);
    }

    double max_radius() const {
        double r = 0.0;
        for (double ri : radius) r = std::max(r, ri);
        return r;
    }

    /// Translational plus rotational kinetic energy of particle i.
    double kinetic_energy(std::size_t i) const {
        return 0.5 * mass[i] * velocity[i].squaredNorm() +
               0.5 * angular_squared_norm(angular_velocity[i]) / inverse_inertia[i];
    }

    template <class F>
    void for_each_array(F&& f) {
        f(position);
        f(velocity);
        f(angle);
        f(angular_velocity);
        f(force);
        f(torque);
        f(radius);
        f(mass);
        f(inverse_mass);
        f(inverse_inertia);
        f(material);
        f(id);
    }
};

}  // namespace talus
