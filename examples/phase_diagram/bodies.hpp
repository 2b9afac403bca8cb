#pragma once
// The runs' bodies: --mass-factor, --disc-masses and --lock-rotation put into a bed.
#include "settings.hpp"
#include "usage_error.hpp"

#include <cstddef>
#include <string>

namespace phase_diagram {

/// --mass-factor: the intruder's mass and moment of inertia times `factor`, its radius kept.
inline void scale_intruder_mass(intruder::bed& b, double factor) {
    if (factor == 1.0) return;
    auto& p = b.particles;
    const std::size_t k = b.intruder;
    p.mass[k] *= factor;
    p.inverse_mass[k] /= factor;
    p.inverse_inertia[k] /= factor;
}

/// A bed file the sweep was given (--bed, or a bed made from it), its problems reported as --bed's.
inline intruder::bed load_given_bed(const fs::path& path) {
    try {
        return intruder::load_bed(path);
    } catch (const talus::invalid_parameter& e) {
        throw usage_error(std::string("--bed: ") + e.what());
    }
}

/// --disc-masses: the disc thickness 2d/3, so that a disc of the mean diameter d keeps its mass.
inline double disc_thickness(const intruder::constants& ph) {
    return 2.0 / 3.0 * ph.mean_diameter;
}

/// The runs' masses put into a bed settled with the paper's: the mass factor and the disc bodies
/// (what --resettle settles).
inline void change_masses(intruder::bed& b, const settings& s) {
    scale_intruder_mass(b, s.mass_factor);
    if (s.disc_masses) intruder::use_disc_bodies(b, disc_thickness(s.physics));
}

/// --lock-rotation: the intruder does not turn.
inline void lock_rotation(intruder::bed& b, const settings& s) {
    if (s.lock_rotation) b.particles.inverse_inertia[b.intruder] = 0.0, b.particles.angular_velocity[b.intruder] = 0.0;
}

/// The runs' bodies in a bed settled with the paper's (the time-step check's bed).
inline void change_bodies(intruder::bed& b, const settings& s) {
    change_masses(b, s);
    lock_rotation(b, s);
}

/// A run's bodies from its bed file: a resettled bed already has its masses (a file stores masses,
/// not the disc bodies' inertia); any other gets change_bodies.
inline void bodies_of_run(intruder::bed& b, const settings& s) {
    if (!s.resettle) return change_bodies(b, s);
    if (s.disc_masses) intruder::use_disc_inertias(b);
    lock_rotation(b, s);
}

}  // namespace phase_diagram
