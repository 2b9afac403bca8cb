#pragma once
// The paper's model composed from talus policies, its physical constants, and how those constants
// become materials and pair parameters for any contact model (so a variant is one alias away).
// Parameters, values and the choices the paper leaves open: docs/intruder.md.

#include <talus/boundary/box.hpp>
#include <talus/contact/cundall_strack.hpp>
#include <talus/contact/hertz_dashpot.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/core/error.hpp>
#include <talus/core/material.hpp>
#include <talus/core/particles.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/neighbor/verlet_list.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace talus::intruder {

/// The paper's contact law: viscoelastic Hertz normal force, viscous tangential force capped by
/// Coulomb friction.
using paper_contact = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;

/// The experiment's system with the contact law, integrator, neighbour search and the intruder's
/// motion as parameters: the container (floor and two side walls) and the driven intruder are what
/// make it the experiment.
template <class Contact = paper_contact, class Integrator = integrate::gear<>, class Neighbor = neighbor::verlet_list,
          class Motion = drive::oscillating>
using intruder_simulation = simulation<space2, Contact, Integrator, boundary::box_walls, Motion, Neighbor>;

/// The paper's model: Hertz + viscous-Coulomb, 6-value Gear, box walls, v_x = A sin(2 pi f t).
using paper_simulation = intruder_simulation<>;

/// The paper's law integrated by position Verlet with the tangential force implicit: stable and
/// accurate at 20-40 times Gear's step (docs/model.md, "Implicit friction").
using implicit_friction_simulation = intruder_simulation<paper_contact, integrate::verlet_implicit_friction>;

/// The paper's model with the intruder dragged one way at a constant speed instead.
using drag_simulation = intruder_simulation<paper_contact, integrate::gear<>, neighbor::verlet_list, drive::drag>;

/// The same system with the drive switched off (used while the bed settles).
template <class Simulation>
struct undriven;
template <class Space, class Contact, class Integrator, class Boundary, class Driver, class Neighbor>
struct undriven<simulation<Space, Contact, Integrator, Boundary, Driver, Neighbor>> {
    using type = simulation<Space, Contact, Integrator, Boundary, drive::none, Neighbor>;
};
template <class Simulation>
using undriven_t = typename undriven<Simulation>::type;

/// Material slots of the experiment.
enum material_slot : std::uint16_t { bed_material = 0, intruder_material = 1, wall_material = 2 };

/// The physical constants of the experiment (SI). Defaults are the paper's values; where the
/// paper is silent the choice is marked and explained in docs/intruder.md.
struct constants {
    double mean_diameter = 0.01;       ///< d [m]
    double diameter_spread = 0.2;      ///< bed diameters uniform in [(1 - s) d, (1 + s) d]
    double bed_density = 2500.0;       ///< glass [kg/m^3]
    double intruder_diameter = 0.06;   ///< D = 6 d [m]
    double intruder_density = 1000.0;  ///< hollow glass [kg/m^3]
    double young_modulus = 5e6;        ///< E [Pa] of the bed discs and the walls (and the intruder, unless set below)
    /// E [Pa] of the intruder alone (the paper's E test); unset: young_modulus. Its contacts with the
    /// bed take Hertz's E* of the two materials, so a rigid intruder doubles E* at most.
    std::optional<double> intruder_young_modulus;
    double poisson_ratio = 0.45;        ///< nu
    double damping_time = 1.5e-6;       ///< a [s] of the viscoelastic normal force
    double tangential_damping = 10.0;   ///< gamma_t [N s/m]
    double friction_bed = 0.3;          ///< mu between bed discs
    double friction_intruder = 0.4;     ///< mu between the intruder and a bed disc
    double friction_wall = 0.3;         ///< mu against the walls (paper silent: as bed-bed)
    double tangential_stiffness = 1e3;  ///< k_t [N/m], only for a Cundall-Strack variant
    /// eta [N s/m] of the hertz_dashpot variant (LAMMPS's constant normal damping; the paper's a
    /// k sqrt(d) for two mean discs at the largest overlap of a 1 m/s impact), only for that variant
    double dashpot_damping = 6.528e-3;
    double gravity = 9.81;  ///< [m/s^2]
    /// Spheres confined to the plane (the paper's masses): m = 4/3 pi r^3 rho, I = 2/5 m r^2.
    body_model body{body::sphere, 0.01};

    double intruder_radius() const { return 0.5 * intruder_diameter; }
    double intruder_mass() const { return body.mass(intruder_radius(), intruder_density); }
    double intruder_modulus() const { return intruder_young_modulus.value_or(young_modulus); }

    /// The E of a like-material pair as stiff as the stiffest pair of the bed: the bed's E, or with
    /// a stiffer intruder the E giving its contacts' E* (E* = E / (2 (1 - nu^2)) for like materials).
    /// What sets the shortest contact time, hence the bed preparation's steps (bed_spec).
    double stiffest_pair_modulus() const {
        if (intruder_modulus() <= young_modulus) return young_modulus;  // exactly, not E(1 + ulp)
        const auto m = materials();
        const double intruder_bed = 2.0 * (1.0 - poisson_ratio * poisson_ratio) * effective_modulus(m[0], m[1]);
        return std::max(young_modulus, intruder_bed);
    }

    void validate() const {
        require_positive("mean diameter", mean_diameter);
        require_in_interval("diameter spread", diameter_spread, 0.0, 1.0, interval_ends::closed_open);
        require_positive("bed density", bed_density);
        require_positive("intruder diameter", intruder_diameter);
        require_positive("intruder density", intruder_density);
        require_positive("young modulus", young_modulus);
        if (intruder_young_modulus) require_positive("intruder young modulus", *intruder_young_modulus);
        require_poisson_ratio("poisson ratio", poisson_ratio);
        require_positive("damping time", damping_time);
        require_positive("tangential damping", tangential_damping);
        require_non_negative("bed friction", friction_bed);
        require_non_negative("intruder friction", friction_intruder);
        require_non_negative("wall friction", friction_wall);
        require_positive("tangential stiffness", tangential_stiffness);
        require_non_negative("dashpot damping", dashpot_damping);
        require_positive("gravity", gravity);
    }

    /// Bed glass, the intruder's hollow glass, the walls (same elastic constants as the glass).
    std::vector<material> materials() const {
        return {material{"glass", young_modulus, poisson_ratio, bed_density},
                material{"hollow glass", intruder_modulus(), poisson_ratio, intruder_density},
                material{"wall", young_modulus, poisson_ratio, bed_density}};
    }
};

/// How the physical constants fill a contact model's pair parameters. Specialise for a new law.
template <class Law>
struct law_parameters;

template <>
struct law_parameters<contact::hertz_viscoelastic> {
    /// `damping_time`: a; the bed is settled with a larger one (docs/intruder.md).
    static contact::hertz_viscoelastic::parameters make(const constants& ph, double, double damping_time) {
        return {damping_time > 0.0 ? damping_time : ph.damping_time};
    }
};
template <>
struct law_parameters<contact::hertz_dashpot> {
    static contact::hertz_dashpot::parameters make(const constants& ph, double, double) { return {ph.dashpot_damping}; }
};
template <>
struct law_parameters<contact::viscous_coulomb> {
    static contact::viscous_coulomb::parameters make(const constants& ph, double friction, double) {
        return {ph.tangential_damping, friction};
    }
};
template <>
struct law_parameters<contact::cundall_strack> {
    static contact::cundall_strack::parameters make(const constants& ph, double friction, double) {
        return {ph.tangential_stiffness, ph.tangential_damping, friction};
    }
};

/// The pair table of the experiment: bed-bed, bed-intruder, walls. `damping_time` <= 0 means the
/// paper's a; a positive value overrides it (settling only).
template <class Contact>
pair_table<typename Contact::pair_parameters> make_interactions(const constants& ph, double damping_time = 0.0) {
    using normal_parameters = law_parameters<typename Contact::normal>;
    using tangential_parameters = law_parameters<typename Contact::tangential>;
    auto pair = [&](double friction) {
        typename Contact::pair_parameters p;
        p.normal = normal_parameters::make(ph, friction, damping_time);
        p.tangential = tangential_parameters::make(ph, friction, damping_time);
        return p;
    };
    pair_table<typename Contact::pair_parameters> table(3);
    table.set(bed_material, bed_material, pair(ph.friction_bed));
    table.set(bed_material, intruder_material, pair(ph.friction_intruder));
    table.set(intruder_material, intruder_material, pair(ph.friction_intruder));
    table.set(bed_material, wall_material, pair(ph.friction_wall));
    // Paper silent; the intruder is kept away from the walls, so this hardly matters.
    table.set(intruder_material, wall_material, pair(ph.friction_intruder));
    table.set(wall_material, wall_material, pair(ph.friction_wall));
    return table;
}

/// A simulation of the container [0, width] x [0, inf) with the experiment's materials.
/// `skin`: Verlet-list skin [m] (default 0.1 d).
template <class Simulation>
Simulation make_simulation(const constants& ph, double width, typename Simulation::driver_type driver = {},
                           double damping_time = 0.0) {
    ph.validate();
    require_positive("width", width);
    using contact_type = typename Simulation::contact_type;
    using neighbor_type = typename Simulation::neighbor_type;
    neighbor_type neighbors = [&] {
        if constexpr (std::is_constructible_v<neighbor_type, double>) {
            return neighbor_type(0.1 * ph.mean_diameter);
        } else {
            return neighbor_type{};
        }
    }();
    Simulation sim(ph.materials(), make_interactions<contact_type>(ph, damping_time),
                   boundary::box_walls(0.0, width, 0.0, wall_material), std::move(driver), std::move(neighbors));
    sim.gravity() = typename Simulation::vector(0.0, -ph.gravity);
    return sim;
}

}  // namespace talus::intruder
