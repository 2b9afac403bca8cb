#pragma once
// The presets (demo, paper): the sizes and drive a preset fills in for flags that are not given.

#include <map>
#include <numbers>
#include <string>

namespace intruder_app {

/// Amplitude and frequency drive an oscillation; speed and ramp_time a drag (a preset of the other
/// motion holds zeros for them).
struct preset {
    std::size_t particles;
    double width, depth, intruder_x, duration, amplitude, frequency, speed, ramp_time, dt, sample_every;
    int snapshots;
};

/// demo: a reduced bed with the paper's physics, the paper's rise case (A = 1 m/s, f = 2.5 Hz) for
/// 1 s, the intruder placed so its stroke (12.7 d) is centred, at dt = 5e-7 s: the production step
/// of the science runs, below Gear's ~5.55e-7 s limit with the paper's gamma_t
/// (docs/figures/science/time_step/README.md; under 3 minutes on two busy cores, docs/intruder.md); paper: the paper's
/// bed and run (20,000 discs, W = 200 d, h0 = 37 d, dt = 1e-6 s, 10 s). intruder_x < 0: the middle.
inline const std::map<std::string, preset>& oscillation_presets() {
    static const double demo_x = 15.0 - 1.0 / (2.0 * std::numbers::pi * 2.5) / 0.01;  // W/2 - A/w, in d
    static const std::map<std::string, preset> presets{
        {"demo", {560, 30.0, 11.0, demo_x, 1.0, 1.0, 2.5, 0.0, 0.0, 5e-7, 1e-3, 6}},
        {"paper", {20000, 200.0, 37.0, -1.0, 10.0, 1.0, 2.5, 0.0, 0.0, 1e-6, 1e-3, 8}},
    };
    return presets;
}

/// A drag: the same beds, dragged at 0.2 m/s for 1 s (demo) or 0.5 m/s for 1.5 s (paper, 74 d),
/// through a 0.05 s ramp, the path centred in the container.
inline const std::map<std::string, preset>& drag_presets() {
    // W/2 - v (T - ramp / 2) / 2, in d
    static const std::map<std::string, preset> presets{
        {"demo", {560, 30.0, 11.0, 15.0 - 0.5 * 0.2 * 0.975 / 0.01, 1.0, 0.0, 0.0, 0.2, 0.05, 5e-7, 1e-3, 6}},
        {"paper", {20000, 200.0, 37.0, 100.0 - 0.5 * 0.5 * 1.475 / 0.01, 1.5, 0.0, 0.0, 0.5, 0.05, 1e-6, 1e-3, 8}},
    };
    return presets;
}

}  // namespace intruder_app
