#pragma once
// Linear spring-dashpot normal force with the damping set from a restitution coefficient.

#include <talus/contact/concepts.hpp>
#include <talus/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace talus::contact {

/// Restitution of the clamped law m x'' = -max(0, k x + gamma x') at damping ratio
/// z = gamma / (2 sqrt(m k)) < 1: the force reaches zero before the overlap does, at
/// w t = pi - atan2(2 z w, w^2 - z^2), w = sqrt(1 - z^2) (units of sqrt(m / k)); e = -x'/v there
/// (Schwager and Poeschel, PRE 75, 051304 (2007)). Exceeds exp(-pi z / w), the unclamped value.
inline double clamped_dashpot_restitution(double damping_ratio) {
    const double z = damping_ratio, w = std::sqrt(1.0 - z * z);
    const double theta = std::numbers::pi - std::atan2(2.0 * z * w, w * w - z * z);
    return -std::exp(-z * theta / w) * (std::cos(theta) - z / w * std::sin(theta));
}

/// The damping ratio whose clamped collision has restitution e, for e in (exp(-2), 1]
/// (exp(-2) is the critically damped limit). Illinois regula falsi from the unclamped ratio,
/// a lower bound; the last answer is kept because every pair of a material pair asks the same.
inline double clamped_dashpot_damping_ratio(double restitution) {
    if (!(restitution > std::exp(-2.0) && restitution <= 1.0))
        throw invalid_parameter("restitution", "must lie in (exp(-2) = 0.135, 1] for a linear spring-dashpot");
    if (restitution == 1.0) return 0.0;
    thread_local double last_restitution = -1.0, last_ratio = 0.0;
    if (restitution == last_restitution) return last_ratio;
    const double log_e = std::log(restitution);
    double lo = -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e), hi = 1.0 - 1e-12;
    double f_lo = clamped_dashpot_restitution(lo) - restitution, f_hi = clamped_dashpot_restitution(hi) - restitution;
    double z = lo;
    for (int it = 0; it < 100 && hi - lo > 1e-15; ++it) {
        z = lo - f_lo * (hi - lo) / (f_hi - f_lo);
        const double f = clamped_dashpot_restitution(z) - restitution;
        if (f == 0.0) break;
        if (f > 0.0) lo = z, f_lo = f, f_hi *= 0.5;
        else hi = z, f_hi = f, f_lo *= 0.5;
    }
    last_restitution = restitution;
    last_ratio = z;
    return z;
}

/// F_n = k d + gamma d_dot, clamped at zero, gamma = 2 z sqrt(m_eff k) with the damping ratio z
/// for which the clamped collision has restitution e (velocity independent).
struct linear_spring_dashpot {
    struct parameters {
        double stiffness = 1e4;    ///< k [N/m]
        double restitution = 0.8;  ///< e in (0, 1]
    };
    struct pair_cache {
        double stiffness;  ///< k [N/m]
        double damping;    ///< gamma [N s/m]
    };

    static pair_cache make_cache(const pair_info& info, const parameters& p) {
        const double gamma =
            2.0 * std::sqrt(info.effective_mass * p.stiffness) * clamped_dashpot_damping_ratio(p.restitution);
        return {p.stiffness, gamma};
    }
    static double force(const pair_cache& c, double overlap, double overlap_rate) {
        return std::max(c.stiffness * overlap + c.damping * overlap_rate, 0.0);
    }
    static double elastic_energy(const pair_cache& c, double overlap) { return 0.5 * c.stiffness * overlap * overlap; }
};

}  // namespace talus::contact
