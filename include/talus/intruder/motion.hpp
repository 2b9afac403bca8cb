#pragma once
// How a run of the experiment is set (run_settings: time, step, sampling, the motion's fields) and
// how each intruder motion drives it (intruder_motion<Profile>: the oscillation, the drag), with
// what the run needs of a simulation type (intruder_system). Definitions: docs/intruder.md.

#include <talus/boundary/box.hpp>
#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/space.hpp>
#include <talus/drive/drivers.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numbers>
#include <string>
#include <type_traits>
#include <utility>

namespace talus::intruder {

/// How the intruder is driven and observed. The motion's own fields: amplitude and frequency for
/// the oscillation, speed and ramp_time for a drag (see intruder_motion).
struct run_settings {
    double amplitude = 1.0;        ///< A [m/s] (oscillation)
    double frequency = 2.5;        ///< f [Hz] (oscillation)
    bool centred_strokes = false;  ///< oscillation: strokes centred on the start (x in [-A/w, A/w]), not [0, 2A/w]
    double speed = 0.5;            ///< v [m/s] (drag; negative drags towards the left wall)
    double ramp_time = 0.05;       ///< the drag reaches its speed through a half-cosine ramp this long [s]
    double duration = 10.0;        ///< simulated time [s]
    double dt = 1e-6;              ///< time step [s]
    double sample_every = 1e-3;    ///< simulated time between samples [s] (rounded to whole steps)
    double initial_window = 1.5;   ///< the initial rise rate is taken over t <= this [s]
    double settled_rate = 0.5;     ///< |rise rate| at the end below this means settled, in d/s
    double wall_margin = 1.0;      ///< the stroke must keep the intruder this far from the walls, in d
    /// The run stops as blown up when an overlap exceeds this fraction of the smaller radius. The
    /// core's default is 0.5; the paper's soft discs (E = 5 MPa) squeezed by the intruder driven at
    /// A = 4 m/s reach about 0.6 (docs/intruder.md), which is the model, not a blow-up.
    double max_overlap_fraction = 0.9;
    int threads = 1;

    /// The fields every motion uses; `intruder_motion<P>::validate` checks the motion's own.
    void validate() const {
        require_non_negative("duration", duration);
        require_positive("dt", dt);
        require_positive("sample every", sample_every);
        require_positive("initial window", initial_window);
        require_positive("settled rate", settled_rate);
        require_non_negative("wall margin", wall_margin);
        if (threads < 1) throw invalid_parameter("threads", "must be at least 1");
        require_positive("max overlap fraction", max_overlap_fraction);
        if (sample_every < dt * (1.0 - 1e-9)) throw invalid_parameter("sample every", "shorter than the time step");
        if (duration / dt > 1e13) throw invalid_parameter("duration", "more than 1e13 steps");
    }
    double angular_frequency() const { return 2.0 * std::numbers::pi * frequency; }
    std::uint64_t steps() const { return static_cast<std::uint64_t>(std::llround(duration / dt)); }
    std::uint64_t sample_steps() const {
        return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(sample_every / dt)));
    }
};

/// How the runner drives the intruder with `drive::prescribed_velocity<Profile>` on its x, and what
/// the checks and the analysis need to know of that motion. Specialise it for a new profile.
/// Valid expressions (`M` = `intruder_motion<Profile>`, `s` a const run_settings):
/// - `M::name` -> const char*                   "oscillating", "drag"
/// - `M::validate(s)`                           throws invalid_parameter naming the motion's field
/// - `M::profile(s)` -> Profile                  x(t) - x(0), starting at t = 0
/// - `M::reach(s)` -> std::pair<double, double>  the range of x(t) - x(0) over the run [m]
/// - `M::reach_text` -> const char*              what that range is called in a refusal ("the stroke 2A/(2 pi f)")
/// - `M::remedy` -> const char*                  what to change when the reach is too long
/// - `M::speed_parameter` -> const char*         the field a too long reach is blamed on
/// - `M::peak_speed(s)` -> double                the fastest the intruder is driven [m/s]
/// - `M::averaging_period(s)` -> double          the final rise is the mean over the last this [s] (0: the last sample)
/// Models: `intruder_motion<drive::sinusoid>` (the paper's), `intruder_motion<drive::constant_velocity>`.
template <class Profile>
struct intruder_motion;

template <>
struct intruder_motion<drive::sinusoid> {
    static constexpr const char* name = "oscillating";
    static constexpr const char* reach_text = "the stroke 2A/(2 pi f)";  // centred or not
    static constexpr const char* remedy = "a smaller amplitude or a higher frequency";
    static constexpr const char* speed_parameter = "amplitude";
    static void validate(const run_settings& s) {
        require_finite("amplitude", s.amplitude);
        require_positive("frequency", s.frequency);
        // A period of fewer than 20 steps is not a drive the step resolves (the stroke's turns).
        if (s.dt > 0.0 && s.frequency * s.dt > 0.05)
            throw invalid_parameter("frequency", "f = " + format_number(s.frequency) + " Hz: its period 1/f spans " +
                                                     format_number(1.0 / (s.frequency * s.dt)) + " steps of dt = " +
                                                     format_number(s.dt) + " s, fewer than 20; lower f or dt");
    }
    static drive::sinusoid profile(const run_settings& s) {
        return {s.amplitude, s.frequency, 0.0, s.centred_strokes ? 0.5 : 1.0};
    }
    /// x(t) - x(0) = A/w (1 - cos w t) spans [0, 2A/w]; centred strokes span [-A/w, A/w].
    static std::pair<double, double> reach(const run_settings& s) {
        const double stroke = 2.0 * s.amplitude / s.angular_frequency();
        if (s.centred_strokes) return {-0.5 * std::abs(stroke), 0.5 * std::abs(stroke)};
        return {std::min(0.0, stroke), std::max(0.0, stroke)};
    }
    static double peak_speed(const run_settings& s) { return std::abs(s.amplitude); }
    static double averaging_period(const run_settings& s) { return 1.0 / s.frequency; }
};

template <>
struct intruder_motion<drive::constant_velocity> {
    static constexpr const char* name = "drag";
    static constexpr const char* reach_text = "the drag v (T - ramp time / 2)";
    static constexpr const char* remedy = "a lower speed or a shorter duration";
    static constexpr const char* speed_parameter = "speed";
    static void validate(const run_settings& s) {
        require_finite("speed", s.speed);
        require_non_negative("ramp time", s.ramp_time);
    }
    static drive::constant_velocity profile(const run_settings& s) { return {s.speed, 0.0, s.ramp_time}; }
    static std::pair<double, double> reach(const run_settings& s) {
        const double end = profile(s).derivatives(s.duration)[0];
        return {std::min(0.0, end), std::max(0.0, end)};
    }
    static double peak_speed(const run_settings& s) { return std::abs(s.speed); }
    static double averaging_period(const run_settings&) { return 0.0; }
};

/// The profile that drives the intruder of simulation type `S`.
template <class S>
using motion_profile_t = typename S::driver_type::profile_type;

/// What the intruder module's runner needs of a simulation type: 2D, box walls, the intruder's x prescribed
/// by a `drive::prescribed_velocity<Profile>` whose intruder_motion<Profile> is defined.
template <class S>
concept intruder_system =
    std::is_same_v<typename S::space_type, space2> && std::is_same_v<typename S::boundary_type, boundary::box_walls> &&
    requires { typename S::driver_type::profile_type; } &&
    std::is_same_v<typename S::driver_type, drive::prescribed_velocity<motion_profile_t<S>>> &&
    requires(const run_settings& s) {
        { intruder_motion<motion_profile_t<S>>::profile(s) } -> std::same_as<motion_profile_t<S>>;
    };

}  // namespace talus::intruder
