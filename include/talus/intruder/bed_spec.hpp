#pragma once
// What bed to build and how (bed_spec), and the checks that refuse a spec before any time is spent.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/intruder/system.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>

namespace talus::intruder {

/// What bed to build and how. Lengths marked "in d" are multiples of the mean diameter.
struct bed_spec {
    std::size_t particles = 20000;  ///< bed discs (the intruder comes on top of these)
    double width = 200.0;           ///< container width, in d
    double depth = 37.0;            ///< intruder centre below the free surface, in d
    double depth_tolerance = 0.5;   ///< accepted |depth - target|, in d
    double intruder_x = -1.0;       ///< intruder centre from the left wall, in d; < 0: the middle
    std::uint64_t seed = 1;

    // --- the protocol (docs/intruder.md) -------------------------------------------------
    double lattice_spacing = 1.25;         ///< nearest-neighbour distance of the deposit lattice, in d
    double deposit_speed = 0.2;            ///< random deposit velocities, uniform in a disc of this radius [m/s]
    double settle_damping_time = 3e-4;     ///< a while pouring and relaxing (the paper's a afterwards) [s]
    double pour_tangential_damping = 0.5;  ///< gamma_t while pouring, so that pour_dt is stable [N s/m]
    double pour_dt = 4e-6;                 ///< time step of the pour [s]
    double pour_energy = 1e-7;             ///< kinetic energy per particle that ends the pour: collapse over [J]
    double relax_dt = 1e-5;                ///< time step of the frictionless, quenched relaxation [s]
    double relax_energy = 1e-17;           ///< kinetic energy per particle that ends the relaxation ... [J]
    double relax_quiet_time = 0.05;        ///< ... after this long without a quench (slow modes of a tall bed) [s]
    double rest_energy = 1e-15;            ///< rest: kinetic energy per particle below this (the paper's) [J]
    double check_dt = 4e-7;                ///< time step of the rest check at the paper's parameters [s]
    double check_time = 0.05;              ///< how long the rest check runs [s]
    double max_stage_time = 30.0;  ///< simulated time a stage may take before the bed is declared unsettleable [s]
    double check_every = 1e-3;     ///< simulated time between kinetic-energy checks [s]
    double surface_column = 2.0;   ///< column width of the free-surface definition, in d
    /// Pour and relax with the paper's law (its friction and gamma_t) instead of pouring with
    /// pour_tangential_damping and relaxing without friction: a friction-prepared bed. The
    /// simulation type must then be stable at the paper's gamma_t at pour_dt and relax_dt
    /// (verlet-implicit is; Gear is not, docs/model.md).
    bool paper_law_throughout = false;
    /// With paper_law_throughout and > 0: every relaxation is this long under the paper's friction
    /// and gamma_t (damping time settle_damping_time), unquenched, and ends there whatever its
    /// energy; the rest check runs check_time without a criterion (the report's metrics give the
    /// energy). The paper's law never meets relax_energy (it creeps towards a frictionless
    /// equilibrium), so this is the bed the paper's law makes in a given time: friction-poured,
    /// still creeping, its creep measured by the runs' undriven controls [s].
    double friction_settle_time = 0.0;
    int max_placement_attempts = 4;
    int threads = 1;  ///< worker threads (results do not depend on it)

    /// The protocol above is set for the paper's E = 5 MPa. A stiffer material has a shorter
    /// contact time, t_c ~ E^(-2/5), and the same damping time gives it a lower restitution
    /// (beta = a (k/m)^(2/5) v^(1/5), k ~ E; docs/model.md). For E > 5 MPa this scales pour_dt,
    /// relax_dt, check_dt and settle_damping_time by (5 MPa / E)^(2/5), so that every settling
    /// collision takes as many steps and loses as much energy as at 5 MPa; a softer one keeps them.
    void scale_to_young_modulus(double young_modulus) {
        require_positive("young modulus", young_modulus);
        constexpr double reference_modulus = 5e6;
        if (young_modulus <= reference_modulus) return;
        const double factor = std::pow(reference_modulus / young_modulus, 0.4);
        pour_dt *= factor;
        relax_dt *= factor;
        check_dt *= factor;
        settle_damping_time *= factor;
    }

    void validate() const {
        if (particles == 0) throw invalid_parameter("particles", "must be positive");
        if (particles > 50'000'000) throw invalid_parameter("particles", "at most 50000000");
        require_positive("width", width);
        require_positive("depth", depth);
        require_positive("depth tolerance", depth_tolerance);
        require_finite("intruder x", intruder_x);
        if (!(lattice_spacing > 1.0)) throw invalid_parameter("lattice spacing", "must exceed 1 (in d)");
        require_non_negative("deposit speed", deposit_speed);
        require_positive("settle damping time", settle_damping_time);
        require_positive("pour tangential damping", pour_tangential_damping);
        require_positive("pour dt", pour_dt);
        require_positive("pour energy", pour_energy);
        require_positive("relax dt", relax_dt);
        require_positive("relax energy", relax_energy);
        require_non_negative("relax quiet time", relax_quiet_time);
        require_positive("rest energy", rest_energy);
        require_positive("check dt", check_dt);
        require_positive("check time", check_time);
        require_positive("max stage time", max_stage_time);
        require_positive("check every", check_every);
        require_positive("surface column", surface_column);
        require_non_negative("friction settle time", friction_settle_time);
        if (friction_settle_time > 0.0 && !paper_law_throughout)
            throw invalid_parameter("friction settle time", "times the paper's law: needs paper_law_throughout");
        if (max_placement_attempts < 1) throw invalid_parameter("max placement attempts", "must be at least 1");
        if (threads < 1) throw invalid_parameter("threads", "must be at least 1");
    }
};

/// Refuses a bed spec that cannot work before any time is spent: bad values, an intruder within
/// 1 d of a wall, a depth outside the expected bed (packing fraction about 0.82).
inline void check_bed_spec(const constants& ph, const bed_spec& spec) {
    ph.validate();
    spec.validate();
    const double d = ph.mean_diameter;
    const double width = spec.width * d;
    const double R = ph.intruder_radius();
    const double x_c = spec.intruder_x < 0.0 ? 0.5 * width : spec.intruder_x * d;
    if (x_c - R < d || x_c + R > width - d)
        throw invalid_parameter("intruder x", "the intruder must sit at least 1 d from both walls (width " +
                                                  format_rounded(spec.width) + " d)");
    const double disc_area = std::numbers::pi / 4.0 * d * d * (1.0 + ph.diameter_spread * ph.diameter_spread / 3.0);
    const double expected_height = static_cast<double>(spec.particles) * disc_area / (0.82 * width);
    if (expected_height - R - 2.0 * d < R + d) {
        // No depth fits (the range below would be empty): too few discs for the width.
        const double needed_height = std::max(spec.depth * d, R + d) + R + 2.0 * d;
        const double needed = std::ceil(needed_height * 0.82 * width / disc_area);
        throw invalid_parameter("particles",
                                std::to_string(spec.particles) + " discs fill a " + format_rounded(spec.width) +
                                    " d wide box only about " + format_rounded(expected_height / d) +
                                    " d high, no depth fits the intruder: at least " + format_rounded(needed) +
                                    " discs (a bed about " + format_rounded(needed_height / d) + " d high)");
    }
    if (spec.depth * d < R + d || spec.depth * d > expected_height - R - 2.0 * d)
        throw invalid_parameter("depth", "target " + format_rounded(spec.depth) + " d does not fit a bed about " +
                                             format_rounded(expected_height / d) + " d high: it must lie in [" +
                                             format_rounded((R + d) / d) + ", " +
                                             format_rounded((expected_height - R - 2.0 * d) / d) + "] d");
}

}  // namespace talus::intruder
