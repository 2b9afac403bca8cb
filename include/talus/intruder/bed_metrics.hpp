#pragma once
// A bed (the particles, the intruder among them, in a box of a given width) and what describes it:
// the free surface, the intruder's depth, the packing fraction, the kinetic energy.

#include <talus/core/error.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/space.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace talus::intruder {

/// A bed: the particles (the intruder among them) in the container [0, width] x [0, inf).
struct bed {
    particle_set<space2> particles;
    std::size_t intruder = std::numeric_limits<std::size_t>::max();  ///< index, or max() for none
    double width = 0.0;                                              ///< [m]

    bool has_intruder() const noexcept { return intruder < particles.size(); }
};

/// Free surface: split the width into columns of about `column` metres; in each, take the top
/// (y + r) of the highest particle whose centre lies in it; average over the columns that hold
/// one. The intruder (index `skip`) is left out. Returns the height above the floor [m].
inline double free_surface(const particle_set<space2>& p, double width, double column,
                           std::size_t skip = std::numeric_limits<std::size_t>::max()) {
    require_positive("width", width);
    require_positive("surface column", column);
    const auto columns = static_cast<std::size_t>(std::max(1.0, std::round(width / column)));
    const double w = width / static_cast<double>(columns);
    std::vector<double> top(columns, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (i == skip) continue;
        const double x = p.position[i].x();
        auto c = static_cast<std::ptrdiff_t>(std::floor(x / w));
        c = std::clamp<std::ptrdiff_t>(c, 0, static_cast<std::ptrdiff_t>(columns) - 1);
        top[static_cast<std::size_t>(c)] = std::max(top[static_cast<std::size_t>(c)], p.position[i].y() + p.radius[i]);
    }
    double sum = 0.0;
    std::size_t used = 0;
    for (double t : top)
        if (std::isfinite(t)) sum += t, ++used;
    return used ? sum / static_cast<double>(used) : 0.0;
}

/// Heights and energies that describe a bed.
struct bed_metrics {
    std::size_t bed_particles = 0;              ///< discs, intruder excluded
    double width = 0.0;                         ///< [m]
    double free_surface = 0.0;                  ///< free-surface height above the floor [m]
    double bed_height = 0.0;                    ///< = free_surface (the floor is at y = 0) [m]
    double intruder_x = 0.0, intruder_y = 0.0;  ///< intruder centre [m]
    double depth = 0.0;                         ///< free_surface - intruder_y [m]
    double kinetic_energy_per_particle = 0.0;   ///< translation + rotation, intruder included [J]
    double packing_fraction = 0.0;              ///< disc area / (width x bed height), intruder included
};

inline bed_metrics measure(const bed& b, double column) {
    bed_metrics m;
    const auto& p = b.particles;
    m.width = b.width;
    m.bed_particles = p.size() - (b.has_intruder() ? 1 : 0);
    m.free_surface = free_surface(p, b.width, column, b.intruder);
    m.bed_height = m.free_surface;
    double area = 0.0, energy = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        area += std::numbers::pi * p.radius[i] * p.radius[i];
        energy += p.kinetic_energy(i);
    }
    m.kinetic_energy_per_particle = p.size() ? energy / static_cast<double>(p.size()) : 0.0;
    m.packing_fraction = m.bed_height > 0.0 ? area / (b.width * m.bed_height) : 0.0;
    if (b.has_intruder()) {
        m.intruder_x = p.position[b.intruder].x();
        m.intruder_y = p.position[b.intruder].y();
        m.depth = m.free_surface - m.intruder_y;
    }
    return m;
}

}  // namespace talus::intruder
