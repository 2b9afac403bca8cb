#pragma once
// The intruder's samples (rise, depth, speed) and the analysis of its rise: the initial rise rate,
// the final rise and rate, the status (reached the surface, settled, still moving). Definitions:
// docs/intruder.md.

#include <talus/core/particles.hpp>
#include <talus/core/space.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/intruder/bed_metrics.hpp>
#include <talus/intruder/motion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace talus::intruder {

/// One sample of the intruder. `rise` = y - y(0); `depth` = free surface (at t) - y.
struct intruder_sample {
    double t, x, y, rise, vx, vy, omega, depth;
};

/// Column names of a sample, in order (the trajectory file's header).
inline const std::vector<std::string>& sample_columns() {
    static const std::vector<std::string> columns{"t", "x", "y", "rise", "vx", "vy", "omega", "depth"};
    return columns;
}

/// A sample's values in the order of sample_columns().
inline std::array<double, 8> sample_values(const intruder_sample& s) {
    return {s.t, s.x, s.y, s.rise, s.vx, s.vy, s.omega, s.depth};
}

/// Samples as one flat vector, 8 values each in column order (how checkpoints keep them), and back.
inline std::vector<double> flatten_samples(const std::vector<intruder_sample>& samples) {
    std::vector<double> flat;
    flat.reserve(8 * samples.size());
    for (const auto& s : samples) {
        const auto v = sample_values(s);
        flat.insert(flat.end(), v.begin(), v.end());
    }
    return flat;
}
inline std::vector<intruder_sample> unflatten_samples(const std::vector<double>& flat) {
    std::vector<intruder_sample> samples;
    for (std::size_t s = 0; s + 8 <= flat.size(); s += 8)
        samples.push_back(
            {flat[s], flat[s + 1], flat[s + 2], flat[s + 3], flat[s + 4], flat[s + 5], flat[s + 6], flat[s + 7]});
    return samples;
}

/// The sample of intruder `k` at time `t`: `y0` its height at t = 0, `width` the container's,
/// `column` the free surface's column width [m].
inline intruder_sample sample_intruder(const particle_set<space2>& p, std::size_t k, double t, double y0, double width,
                                       double column) {
    const double surface = free_surface(p, width, column, k);
    return {t,
            p.position[k].x(),
            p.position[k].y(),
            p.position[k].y() - y0,
            p.velocity[k].x(),
            p.velocity[k].y(),
            p.angular_velocity[k],
            surface - p.position[k].y()};
}

enum class rise_status { reached_surface, settled, still_moving };

inline std::string_view to_string(rise_status s) {
    switch (s) {
        case rise_status::reached_surface:
            return "reached_surface";
        case rise_status::settled:
            return "settled";
        case rise_status::still_moving:
            return "still_moving";
    }
    return "unknown";
}

/// What the run says about the rise (definitions in docs/intruder.md).
struct rise_analysis {
    double initial_window = 0.0;            ///< min(initial_window, duration) [s]
    double initial_rise_rate = 0.0;         ///< (y(t_w) - y(0)) / t_w: the mean dy/dt over t <= t_w [m/s]
    double initial_rise_rate_fit = 0.0;     ///< least-squares slope of y over t <= t_w [m/s]
    double final_rise = 0.0;                ///< mean rise over the last drive period (last sample if shorter) [m]
    double final_rate = 0.0;                ///< least-squares slope of y over the last quarter [m/s]
    double max_rise = 0.0, min_rise = 0.0;  ///< [m]
    double surface_time = std::numeric_limits<double>::quiet_NaN();  ///< first sample at the surface [s]
    rise_status status = rise_status::still_moving;
};

namespace detail {
/// Least-squares slope of y(t) over samples [first, last).
inline double slope(const std::vector<intruder_sample>& s, std::size_t first, std::size_t last) {
    if (last - first < 2) return 0.0;
    double mt = 0.0, my = 0.0;
    for (std::size_t k = first; k < last; ++k) mt += s[k].t, my += s[k].y;
    const double n = static_cast<double>(last - first);
    mt /= n, my /= n;
    double stt = 0.0, sty = 0.0;
    for (std::size_t k = first; k < last; ++k)
        stt += (s[k].t - mt) * (s[k].t - mt), sty += (s[k].t - mt) * (s[k].y - my);
    return stt > 0.0 ? sty / stt : 0.0;
}
}  // namespace detail

/// Analyses samples (in time order, the first at t = 0) of a run driven by `Profile`.
/// `surface_reach`: a sample with depth <= this counts as at the surface [m]; `settled_rate` [m/s].
template <class Profile = drive::sinusoid>
rise_analysis analyse_rise(const std::vector<intruder_sample>& s, const run_settings& spec, double surface_reach,
                           double settled_rate) {
    rise_analysis a;
    if (s.empty()) return a;
    const double t_end = s.back().t;
    a.initial_window = std::min(spec.initial_window, t_end);
    // The sample closest to the end of the window (samples are on a regular grid).
    std::size_t w = 0;
    while (w + 1 < s.size() && s[w + 1].t <= a.initial_window * (1.0 + 1e-12)) ++w;
    if (s[w].t > 0.0) a.initial_rise_rate = (s[w].y - s[0].y) / s[w].t;
    a.initial_rise_rate_fit = detail::slope(s, 0, w + 1);

    const double period = intruder_motion<Profile>::averaging_period(spec);
    std::size_t first = s.size() - 1;
    if (t_end >= period)
        while (first > 0 && s[first - 1].t >= t_end - period * (1.0 + 1e-12)) --first;
    double sum = 0.0;
    for (std::size_t k = first; k < s.size(); ++k) sum += s[k].rise;
    a.final_rise = sum / static_cast<double>(s.size() - first);

    const double quarter = std::max(0.25 * t_end, std::min(period, t_end));
    std::size_t q = s.size() - 1;
    while (q > 0 && s[q - 1].t >= t_end - quarter * (1.0 + 1e-12)) --q;
    a.final_rate = detail::slope(s, q, s.size());

    a.max_rise = a.min_rise = s[0].rise;
    for (const auto& x : s) {
        a.max_rise = std::max(a.max_rise, x.rise);
        a.min_rise = std::min(a.min_rise, x.rise);
        if (std::isnan(a.surface_time) && x.depth <= surface_reach) a.surface_time = x.t;
    }
    if (!std::isnan(a.surface_time)) a.status = rise_status::reached_surface;
    else if (std::abs(a.final_rate) < settled_rate) a.status = rise_status::settled;
    else a.status = rise_status::still_moving;
    return a;
}

}  // namespace talus::intruder
