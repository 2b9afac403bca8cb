#pragma once
// Viscous tangential force capped by Coulomb friction (Haff and Werner 1986); no contact memory.

#include <talus/contact/concepts.hpp>
#include <talus/core/exponential.hpp>

#include <algorithm>
#include <cmath>

namespace talus::contact {

/// F_t = -(v_t / |v_t|) min(gamma_t |v_t|, mu F_n).
struct viscous_coulomb {
    struct parameters {
        double damping = 10.0;  ///< gamma_t [N s/m]
        double friction = 0.3;  ///< mu
    };
    struct pair_cache {
        double damping;
        double friction;
    };
    template <class Vector>
    using history = no_history;
    static constexpr bool has_history = false;

    static pair_cache make_cache(const pair_info&, const parameters& p) { return {p.damping, p.friction}; }

    template <class Vector>
    static Vector force(const pair_cache& c, double normal_force, const Vector& vt, const Vector& /*normal*/,
                        const no_history&, double /*dt*/, no_history&) {
        const double cap = c.friction * normal_force;
        const double vt2 = vt.squaredNorm();
        if (c.damping * c.damping * vt2 <= cap * cap) return -c.damping * vt;
        return (-cap / std::sqrt(vt2)) * vt;
    }

    /// What a step h of one contact needs (implicit_tangential_law). Alone, a sticking contact's
    /// slip decays at the rate gamma k (`inverse_mass` k: slip change per unit impulse); over the
    /// step by `decay` = exp(-a), a = h gamma k, and a constant slip forcing counts with the weight
    /// w = (1 - exp(-a)) / a. The exact end slip from the start slip s0 and the end slip s_free
    /// without the contact's impulse is s_end = decay s0 + w (s_free - s0), so the impulse
    /// J = (s_end - s_free) / k = offset + slope s_free, capped at h mu F_n.
    struct relaxation {
        double offset;  ///< (decay - w) s0 / k
        double slope;   ///< (w - 1) / k
        double cap;     ///< h mu F_n
    };
    static double relaxation_rate(const pair_cache& c, double inverse_mass) { return c.damping * inverse_mass; }
    static relaxation relax(const pair_cache& c, double normal_force, double inverse_mass, double h, double decay,
                            double start_slip) {
        const double a = h * c.damping * inverse_mass;
        const double inverse_slip_mass = 1.0 / inverse_mass;
        // (1 - e^-a) / a; its series below a = 1e-2 (no cancellation), error < 1e-17 there.
        const double weight = a < 1e-2 ? 1.0 - a * (0.5 - a * (1.0 / 6.0 - a * (1.0 / 24.0 - a / 120.0)))
                                       : (1.0 - decay) * inverse_slip_mass / (h * c.damping);
        return {(decay - weight) * start_slip * inverse_slip_mass, (weight - 1.0) * inverse_slip_mass,
                h * c.friction * normal_force};
    }
    /// The impulse J along the tangent over the step: the one that gives the contact the slip of
    /// the exact solution of s' = -gamma k s + g (g constant: everything else's slip change),
    /// capped at h mu F_n (then the force is exactly mu F_n). `free_slip`: the slip at the end of
    /// the step without this contact's impulse. Derivation: docs/model.md, "Implicit friction".
    [[gnu::always_inline]] static double implicit_impulse(const relaxation& r, double free_slip) {
        return std::min(std::max(r.offset + r.slope * free_slip, -r.cap),
                        r.cap);  // branch-free: sweeps visit every contact
    }
};

}  // namespace talus::contact
