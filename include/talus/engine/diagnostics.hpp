#pragma once
// simulation's diagnostics: energies and the count of touching pairs, from the state alone.

#include <talus/engine/simulation.hpp>

#include <cstddef>

namespace talus {

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline double simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) e += particles_.kinetic_energy(i);
    return e;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline double simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::gravitational_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) e -= particles_.mass[i] * gravity_.dot(particles_.position[i]);
    return e;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline double simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::elastic_energy() const {
    double e = 0.0;
    const auto& p = particles_;
    for (const auto& c : contacts_) {
        vector d = p.position[c.j] - p.position[c.i];
        axes_.minimum_image(d);
        const double overlap = p.radius[c.i] + p.radius[c.j] - d.norm();
        if (overlap > 0.0) e += Contact::normal::elastic_energy(c.cache.normal, overlap);
    }
    for (std::size_t i = 0; i < p.size(); ++i)
        boundary_.for_each_wall_contact(p.position[i], p.radius[i], [&](std::size_t, double overlap, const vector&) {
            e += Contact::normal::elastic_energy(wall_cache_[i].normal, overlap);
        });
    return e;
}

template <space_type Space, contact::contact_model Contact, integrate::integrator Integrator,
          boundary::boundary Boundary, drive::driver Driver, neighbor::neighbor_search Neighbor>
    requires integrate::integrator_for<Integrator, Contact>
inline std::size_t simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>::touching_pairs() const {
    std::size_t count = 0;
    for (const auto& c : contacts_) {
        vector d = particles_.position[c.j] - particles_.position[c.i];
        axes_.minimum_image(d);
        const double reach = particles_.radius[c.i] + particles_.radius[c.j];
        if (d.squaredNorm() < reach * reach) ++count;
    }
    return count;
}

}  // namespace talus
