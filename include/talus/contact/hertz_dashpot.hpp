#pragma once
// Hertz normal force with a constant-coefficient dashpot: LAMMPS's `pair granular hertz/material
// ... damping velocity limit_damping`, the normal law of tools/lammps-intruder.in. A variant, not
// the paper's law (hertz_viscoelastic, whose damping grows as sqrt(d)): it lets talus run LAMMPS's
// law, so that a difference between the two codes can be split into law and code.

#include <talus/contact/concepts.hpp>
#include <talus/core/error.hpp>

#include <algorithm>
#include <cmath>

namespace talus::contact {

/// F_n = k d^{3/2} + eta d_dot, clamped at zero, with k = (4/3) E* sqrt(R_eff) and eta constant.
struct hertz_dashpot {
    struct parameters {
        double damping = 6.528e-3;  ///< eta [N s/m] (tools/lammps-intruder.in's default)
    };
    struct pair_cache {
        double stiffness;  ///< k [N/m^{3/2}]
        double damping;    ///< eta [N s/m]
    };

    static pair_cache make_cache(const pair_info& info, const parameters& p) {
        require_non_negative("dashpot damping", p.damping);
        return {4.0 / 3.0 * effective_modulus(info.first, info.second) * std::sqrt(info.effective_radius), p.damping};
    }
    static double force(const pair_cache& c, double overlap, double overlap_rate) {
        return std::max(c.stiffness * overlap * std::sqrt(overlap) + c.damping * overlap_rate, 0.0);
    }
    static double elastic_energy(const pair_cache& c, double overlap) {
        return 0.4 * c.stiffness * overlap * overlap * std::sqrt(overlap);
    }
};

}  // namespace talus::contact
