#pragma once
// The cavity model of Huang, Ran and Blumenfeld (seed paper, section IV): the bounds of rising and
// sinking of a horizontally oscillating intruder, its dimensionless groups, and an estimator of the
// critical acceleration g_c from sweep data. Derivations: docs/reproduction.md.

#include <talus/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace talus::theory {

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
inline double minimal_amplitude(const cavity_parameters& p) { return std::sqrt(p.gravity * p.intruder_diameter / 2.0); }

/// g_c = 2 phi / (epsilon M): sinking needs A omega >= g_c (eq. SinkCondition).
inline double critical_acceleration(const cavity_parameters& p) {
    return 2.0 * p.mobilising_force / (p.epsilon * p.intruder_mass);
}

/// phi = epsilon M g_c / 2: the mobilising force implied by a measured g_c.
inline double mobilising_force_from(double g_c, const cavity_parameters& p) { return 0.5 * p.epsilon * p.intruder_mass * g_c; }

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

/// g_c from sweep data: the threshold in A omega that best separates sinking runs
/// (rise_rate < -tolerance) from the others, refined by linear interpolation, between the two
/// values of A omega that bracket it, of where the rise rate crosses -tolerance. Runs at the same
/// A omega (seeds of one point, or A f products that coincide) are one value: the threshold lies
/// between values, and the interpolation uses their mean rate, so the result depends only on the
/// set of runs, not on their order. The uncertainty is half the bracketing interval, widened to
/// cover every threshold that separates equally well.
struct threshold_estimate {
    double value;
    double uncertainty;
    int misclassified;  ///< runs on the wrong side of the threshold
};

inline threshold_estimate estimate_critical_acceleration(std::vector<rise_sample> samples, double tolerance = 0.0) {
    if (samples.size() < 2) throw invalid_parameter("samples", "at least two runs are needed to estimate g_c");
    for (const auto& s : samples) {
        require_finite("acceleration", s.acceleration);
        require_finite("rise_rate", s.rise_rate);
    }
    std::sort(samples.begin(), samples.end(), [](const rise_sample& a, const rise_sample& b) {
        return a.acceleration < b.acceleration;
    });
    auto sinking = [tolerance](const rise_sample& s) { return s.rise_rate < -tolerance; };
    struct level {
        double acceleration, mean_rate;
        int sinking, others;
    };
    std::vector<level> levels;
    for (std::size_t m = 0; m < samples.size();) {
        std::size_t end = m;
        level l{samples[m].acceleration, 0.0, 0, 0};
        for (; end < samples.size() && samples[end].acceleration == l.acceleration; ++end) {
            l.mean_rate += samples[end].rise_rate;
            (sinking(samples[end]) ? l.sinking : l.others) += 1;
        }
        l.mean_rate /= static_cast<double>(end - m);
        levels.push_back(l);
        m = end;
    }
    const std::size_t n = levels.size();
    if (n < 2) throw invalid_parameter("samples", "at least two values of A omega are needed to estimate g_c");
    // Threshold between levels k-1 and k (k = 0: below all; k = n: above all).
    std::vector<int> errors(n + 1, 0);
    for (std::size_t k = 0; k <= n; ++k)
        for (std::size_t m = 0; m < n; ++m) errors[k] += m < k ? levels[m].sinking : levels[m].others;
    const int best = *std::min_element(errors.begin(), errors.end());
    std::size_t first = n + 1, last = 0;
    for (std::size_t k = 0; k <= n; ++k)
        if (errors[k] == best) first = std::min(first, k), last = std::max(last, k);
    if (first == 0 || last == n)
        throw invalid_parameter("samples", "no sinking/non-sinking boundary inside the sampled range of A omega");
    auto crossing = [&](std::size_t k) {
        const level& lo = levels[k - 1];
        const level& hi = levels[k];
        const double lo_excess = lo.mean_rate + tolerance;  // > 0 above the sinking line
        if (lo.mean_rate > hi.mean_rate)
            return std::clamp(lo.acceleration + lo_excess * (hi.acceleration - lo.acceleration) / (lo.mean_rate - hi.mean_rate),
                              lo.acceleration, hi.acceleration);
        return 0.5 * (lo.acceleration + hi.acceleration);
    };
    const double low = levels[first - 1].acceleration;
    const double high = levels[last].acceleration;
    double value = 0.0;
    for (std::size_t k = first; k <= last; ++k) value += crossing(k);
    value /= static_cast<double>(last - first + 1);
    return {value, 0.5 * (high - low), best};
}

/// One run of a sweep with its drive: the amplitude and the frequency, not only A omega.
struct sweep_sample {
    double amplitude;  ///< A [m/s]
    double frequency;  ///< f [Hz]
    double rise_rate;  ///< [m/s]; negative = sinking

    [[nodiscard]] double acceleration() const { return amplitude * 2.0 * std::numbers::pi * frequency; }
};

/// The estimate of g_c from the runs of one amplitude; `estimate` is empty when those runs have
/// no sinking/non-sinking boundary, and `note` says why.
struct amplitude_threshold {
    double amplitude;
    std::size_t runs;
    std::optional<threshold_estimate> estimate;
    std::string note;
};

/// g_c at each amplitude on its own, in increasing A: estimate_critical_acceleration on the runs
/// of that amplitude (along f, since A omega = 2 pi A f). The cavity model's sinking condition
/// says the threshold in A omega does not depend on A; these estimates test that.
inline std::vector<amplitude_threshold> estimate_critical_acceleration_by_amplitude(const std::vector<sweep_sample>& samples,
                                                                                     double tolerance = 0.0) {
    std::vector<double> amplitudes;
    for (const auto& s : samples) {
        require_finite("amplitude", s.amplitude);
        require_finite("frequency", s.frequency);
        amplitudes.push_back(s.amplitude);
    }
    std::sort(amplitudes.begin(), amplitudes.end());
    amplitudes.erase(std::unique(amplitudes.begin(), amplitudes.end()), amplitudes.end());
    std::vector<amplitude_threshold> out;
    for (double a : amplitudes) {
        std::vector<rise_sample> at_a;
        for (const auto& s : samples)
            if (s.amplitude == a) at_a.push_back({s.acceleration(), s.rise_rate});
        amplitude_threshold t{a, at_a.size(), std::nullopt, {}};
        try {
            t.estimate = estimate_critical_acceleration(at_a, tolerance);
        } catch (const invalid_parameter& e) {
            t.note = e.what();
        }
        out.push_back(std::move(t));
    }
    return out;
}

}  // namespace talus::theory
