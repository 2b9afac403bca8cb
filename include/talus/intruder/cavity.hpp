#pragma once
// The cavity model of Huang, Ran and Blumenfeld (seed paper, section IV): the bounds of rising and
// sinking of a horizontally oscillating intruder, its dimensionless groups, and an estimator of the
// critical acceleration g_c from sweep data. The numbers: docs/figures/science/README.md,
// "The cavity model's numbers"; measured at each amplitude: docs/figures/science/bounds/README.md.

#include <talus/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace talus::intruder {

/// Intruder and bed properties the cavity model needs (SI units).
struct cavity_parameters {
    double intruder_diameter = 0.06;  ///< D [m]
    double gravity = 9.81;            ///< g [m/s^2]
    double intruder_mass = 0.113;     ///< M [kg]
    double alpha = 2.0;               ///< avalanche factor: (n_av + n_top) = alpha n_top
    double epsilon = 0.5;             ///< fraction of the stroke energy spent fluidising the base
    double mobilising_force = 3.0;    ///< phi [N]: mean force to move a base particle one diameter

    void validate() const {
        require_positive("intruder_diameter", intruder_diameter);
        require_positive("gravity", gravity);
        require_positive("intruder_mass", intruder_mass);
        require_positive("alpha", alpha);
        require_positive("epsilon", epsilon);
        require_positive("mobilising_force", mobilising_force);
    }
};

/// f_c = (alpha / 2) sqrt(g / (2 D)): no rise above it (eq. YRise0).
inline double critical_frequency(const cavity_parameters& p) {
    return 0.5 * p.alpha * std::sqrt(p.gravity / (2.0 * p.intruder_diameter));
}

/// A_min = sqrt(g D / 2): no rise below it (eq. Amin).
inline double minimal_amplitude(const cavity_parameters& p) {
    return std::sqrt(p.gravity * p.intruder_diameter / 2.0);
}

/// g_c = 2 phi / (epsilon M): sinking needs A omega >= g_c (eq. SinkCondition).
inline double critical_acceleration(const cavity_parameters& p) {
    return 2.0 * p.mobilising_force / (p.epsilon * p.intruder_mass);
}

/// phi = epsilon M g_c / 2: the mobilising force implied by a measured g_c.
inline double mobilising_force_from(double g_c, const cavity_parameters& p) {
    return 0.5 * p.epsilon * p.intruder_mass * g_c;
}

/// Gamma = sqrt(2 D / g) f / (2 alpha), the paper's definition; f = f_c is Gamma = 1/4.
inline double gamma_number(double frequency, const cavity_parameters& p) {
    return std::sqrt(2.0 * p.intruder_diameter / p.gravity) * frequency / (2.0 * p.alpha);
}

/// Omega = sqrt(2 / (g D)) A; A = A_min is Omega = 1.
inline double omega_number(double amplitude, const cavity_parameters& p) {
    return std::sqrt(2.0 / (p.gravity * p.intruder_diameter)) * amplitude;
}

/// Lambda = 2 M A omega / (epsilon phi), omega = 2 pi f, the paper's definition; A omega = g_c is
/// Lambda = 4 / epsilon^2.
inline double lambda_number(double amplitude, double frequency, const cavity_parameters& p) {
    return 2.0 * p.intruder_mass * amplitude * 2.0 * std::numbers::pi * frequency / (p.epsilon * p.mobilising_force);
}

/// The model's verdict for one (A, f): may the intruder rise, may it sink.
struct cavity_prediction {
    bool may_rise;  ///< f <= f_c and A >= A_min
    bool may_sink;  ///< A omega >= g_c
};
inline cavity_prediction predict(double amplitude, double frequency, double g_c, const cavity_parameters& p) {
    const double a_omega = amplitude * 2.0 * std::numbers::pi * frequency;
    return {frequency <= critical_frequency(p) && amplitude >= minimal_amplitude(p), a_omega >= g_c};
}

/// One run of a sweep: the drive's acceleration amplitude A omega and the measured initial rise rate.
struct rise_sample {
    double acceleration;  ///< A omega [m/s^2]
    double rise_rate;     ///< [m/s]; negative = sinking
};

/// A threshold estimated from sweep data, with its uncertainty.
struct threshold_estimate {
    double value;
    double uncertainty;
    int misclassified;  ///< runs on the wrong side of the threshold
};

namespace detail {

struct rate_point {
    double x;     ///< the swept variable: A omega, or f
    double rate;  ///< initial rise rate [m/s]
};

/// The threshold in x above which runs are `beyond` it (sinking; or not rising) that best
/// separates them from the others, refined by linear interpolation, between the two values of x
/// that bracket it, of where the rate crosses `level`. Runs at one x are one value (no threshold
/// between them; their mean rate in the interpolation), so the result depends on the set of runs,
/// not their order. The uncertainty is half the bracketing interval, widened to cover every
/// threshold that separates equally well.
template <class Beyond>
threshold_estimate separate(std::vector<rate_point> points, double level, Beyond beyond, const char* x_name,
                            const char* what, const char* boundary) {
    if (points.size() < 2)
        throw invalid_parameter("samples", std::string("at least two runs are needed to estimate ") + what);
    std::sort(points.begin(), points.end(), [](const rate_point& a, const rate_point& b) { return a.x < b.x; });
    struct group {
        double x, mean_rate;
        int beyond, others;
    };
    std::vector<group> groups;
    for (std::size_t m = 0; m < points.size();) {
        std::size_t end = m;
        group g{points[m].x, 0.0, 0, 0};
        for (; end < points.size() && points[end].x == g.x; ++end) {
            g.mean_rate += points[end].rate;
            (beyond(points[end].rate) ? g.beyond : g.others) += 1;
        }
        g.mean_rate /= static_cast<double>(end - m);
        groups.push_back(g);
        m = end;
    }
    const std::size_t n = groups.size();
    if (n < 2)
        throw invalid_parameter("samples",
                                std::string("at least two values of ") + x_name + " are needed to estimate " + what);
    // Threshold between groups k-1 and k (k = 0: below all; k = n: above all).
    std::vector<int> errors(n + 1, 0);
    for (std::size_t k = 0; k <= n; ++k)
        for (std::size_t m = 0; m < n; ++m) errors[k] += m < k ? groups[m].beyond : groups[m].others;
    const int best = *std::min_element(errors.begin(), errors.end());
    std::size_t first = n + 1, last = 0;
    for (std::size_t k = 0; k <= n; ++k)
        if (errors[k] == best) first = std::min(first, k), last = std::max(last, k);
    if (first == 0 || last == n)
        throw invalid_parameter("samples",
                                std::string("no ") + boundary + " boundary inside the sampled range of " + x_name);
    auto crossing = [&](std::size_t k) {
        const group& lo = groups[k - 1];
        const group& hi = groups[k];
        if (lo.mean_rate > hi.mean_rate)
            return std::clamp(lo.x + (lo.mean_rate - level) * (hi.x - lo.x) / (lo.mean_rate - hi.mean_rate), lo.x,
                              hi.x);
        return 0.5 * (lo.x + hi.x);
    };
    double value = 0.0;
    for (std::size_t k = first; k <= last; ++k) value += crossing(k);
    value /= static_cast<double>(last - first + 1);
    return {value, 0.5 * (groups[last].x - groups[first - 1].x), best};
}

}  // namespace detail

/// g_c from sweep data: the threshold in A omega above which runs sink (rise_rate < -tolerance),
/// interpolated where the rate crosses -tolerance (detail::separate).
inline threshold_estimate estimate_critical_acceleration(const std::vector<rise_sample>& samples,
                                                         double tolerance = 0.0) {
    std::vector<detail::rate_point> points;
    for (const auto& s : samples) {
        require_finite("acceleration", s.acceleration);
        require_finite("rise_rate", s.rise_rate);
        points.push_back({s.acceleration, s.rise_rate});
    }
    return detail::separate(
        std::move(points), -tolerance, [tolerance](double rate) { return rate < -tolerance; }, "A omega", "g_c",
        "sinking/non-sinking");
}

/// One run of a sweep with its drive: the amplitude and the frequency, not only A omega.
struct sweep_sample {
    double amplitude;  ///< A [m/s]
    double frequency;  ///< f [Hz]
    double rise_rate;  ///< [m/s]; negative = sinking

    [[nodiscard]] double acceleration() const { return amplitude * 2.0 * std::numbers::pi * frequency; }
};

/// An estimate from the runs of one amplitude; `estimate` is empty when those runs have no
/// boundary, and `note` says why.
struct amplitude_threshold {
    double amplitude;
    std::size_t runs;
    std::optional<threshold_estimate> estimate;
    std::string note;
};

namespace detail {

/// `estimate(runs of one amplitude)` for each amplitude, in increasing A.
template <class Estimate>
std::vector<amplitude_threshold> by_amplitude(const std::vector<sweep_sample>& samples, Estimate estimate) {
    std::vector<double> amplitudes;
    for (const auto& s : samples) {
        require_finite("amplitude", s.amplitude);
        require_finite("frequency", s.frequency);
        require_finite("rise_rate", s.rise_rate);
        amplitudes.push_back(s.amplitude);
    }
    std::sort(amplitudes.begin(), amplitudes.end());
    amplitudes.erase(std::unique(amplitudes.begin(), amplitudes.end()), amplitudes.end());
    std::vector<amplitude_threshold> out;
    for (double a : amplitudes) {
        std::vector<sweep_sample> at_a;
        for (const auto& s : samples)
            if (s.amplitude == a) at_a.push_back(s);
        amplitude_threshold t{a, at_a.size(), std::nullopt, {}};
        try {
            t.estimate = estimate(at_a);
        } catch (const invalid_parameter& e) {
            t.note = e.what();
        }
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace detail

/// g_c at each amplitude on its own [m/s^2]: estimate_critical_acceleration on the runs of that
/// amplitude (along f, since A omega = 2 pi A f). The cavity model's sinking condition says the
/// threshold in A omega does not depend on A; these estimates test that.
inline std::vector<amplitude_threshold> estimate_critical_acceleration_by_amplitude(
    const std::vector<sweep_sample>& samples, double tolerance = 0.0) {
    return detail::by_amplitude(samples, [tolerance](const std::vector<sweep_sample>& at_a) {
        std::vector<rise_sample> runs;
        for (const auto& s : at_a) runs.push_back({s.acceleration(), s.rise_rate});
        return estimate_critical_acceleration(runs, tolerance);
    });
}

/// The highest frequency of rising at each amplitude on its own [Hz]: the threshold in f above
/// which runs do not rise (rise_rate <= tolerance), interpolated where the rate crosses
/// +tolerance. The cavity model's f_c says no rise above 9.04 Hz whatever A; these test that.
inline std::vector<amplitude_threshold> estimate_rise_frequency_by_amplitude(const std::vector<sweep_sample>& samples,
                                                                             double tolerance = 0.0) {
    return detail::by_amplitude(samples, [tolerance](const std::vector<sweep_sample>& at_a) {
        std::vector<detail::rate_point> points;
        for (const auto& s : at_a) points.push_back({s.frequency, s.rise_rate});
        return detail::separate(
            std::move(points), tolerance, [tolerance](double rate) { return !(rate > tolerance); }, "f",
            "the rise frequency", "rising/non-rising");
    });
}

}  // namespace talus::intruder
