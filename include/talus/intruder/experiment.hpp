#pragma once
// The experiment: a prepared bed, the intruder driven horizontally (the paper's v_x = A sin(2 pi f t),
// or a one-way drag; y and rotation free), sampled by an observer; and the analysis of its rise
// (initial rise rate, final rise, status). Definitions: docs/intruder.md. The steps, checkpoints and
// stop requests are the framework runner's (run/runner.hpp).

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/intruder/bed.hpp>
#include <talus/intruder/system.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/run/runner.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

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

/// Result of a run.
struct run_result {
    std::vector<intruder_sample> samples;
    rise_analysis analysis;
    std::uint64_t steps = 0;
    double wall_seconds = 0.0;
    double steps_per_second = 0.0;
    double particle_steps_per_second = 0.0;
    double stroke_lower = 0.0, stroke_upper = 0.0;  ///< range of the intruder centre's x [m]
    /// An implicit-friction integrator's solve (this part of the run): mean and most sweeps per
    /// step, steps that stopped unconverged. Zero for the other integrators.
    double friction_sweeps_mean = 0.0;
    unsigned friction_sweeps_most = 0;
    std::uint64_t friction_unconverged_steps = 0;
};

/// Observer of a run: gets every sample and regular progress reports. The defaults do nothing.
struct null_observer {
    template <class Simulation>
    void sample(const intruder_sample&, const Simulation&) {}
    void progress(double /*t*/, std::uint64_t /*step*/, std::uint64_t /*steps*/) {}
};

/// Checks the motion's fields and that the intruder's path stays `spec.wall_margin` d clear of the walls.
template <class Profile = drive::sinusoid>
void check_stroke(const bed& b, const constants& ph, const run_settings& spec) {
    using motion = intruder_motion<Profile>;
    motion::validate(spec);
    const double x0 = b.particles.position[b.intruder].x();
    const double R = b.particles.radius[b.intruder];
    const auto [lo, hi] = motion::reach(spec);
    const double margin = spec.wall_margin * ph.mean_diameter;
    if (x0 + lo - R < margin || x0 + hi + R > b.width - margin)
        throw invalid_parameter(motion::speed_parameter,
                                std::string(motion::reach_text) + " = " + format_rounded((hi - lo) / ph.mean_diameter) +
                                    " d from x0 = " + format_rounded(x0 / ph.mean_diameter) +
                                    " d brings the intruder within " + format_rounded(spec.wall_margin) +
                                    " d of a wall (width " + format_rounded(b.width / ph.mean_diameter) +
                                    " d); use a wider bed, another intruder x, " + motion::remedy);
}

/// Where a long run keeps its state, so that an interrupted run continues instead of starting
/// over: the complete simulation and the samples so far are saved atomically to `file` every
/// `every` simulated seconds. A run that finds `file` written by the same run (equal
/// `fingerprint`, which should identify every input) continues from it and gives the same bits as
/// an uninterrupted one; a file of another run is ignored and overwritten. The file is removed
/// when the run completes. An empty `file` (the default) disables checkpoints.
struct run_checkpoint {
    std::filesystem::path file;
    double every = 0.0;       ///< simulated time between saves [s]
    std::string fingerprint;  ///< identifies the run's inputs
    /// Asked between chunks of steps (at most 1,000): true saves a checkpoint there and throws
    /// run_stopped (a program's signal handler sets what it reads; the run resumes from the file).
    std::function<bool()> stop_requested{};
    bool enabled() const { return !file.empty() && every > 0.0; }
};

/// run_experiment stopped on request (run_checkpoint::stop_requested), its state saved.
using run_stopped = run::stopped;

/// The simulation of a run on bed `b`, initialised at t = 0: the intruder driven by the spec's motion,
/// the bed's particles, the spec's threads and overlap bound. run_experiment's, and that of a program
/// that runs the steps itself (the intruder program's robust run).
template <intruder_system Simulation>
Simulation make_driven_simulation(const constants& ph, const bed& b, const run_settings& spec) {
    auto sim = make_simulation<Simulation>(
        ph, b.width,
        typename Simulation::driver_type(b.intruder, 0, intruder_motion<motion_profile_t<Simulation>>::profile(spec)));
    sim.particles() = b.particles;
    sim.set_threads(spec.threads);
    sim.set_health_check(100, spec.max_overlap_fraction);
    sim.initialize(spec.dt, 0.0);
    return sim;
}

namespace detail {
/// run_experiment's sampling: a sample every `every` steps and at the last, each shown to the
/// caller's observer; the samples so far are its checkpoint state.
template <class Observer>
struct intruder_sampler {
    std::vector<intruder_sample>& samples;
    Observer& observe;
    std::size_t intruder;
    double y0, width, column;
    std::uint64_t every, last_step;

    run::schedule when() const { return run::schedule::every_n(every); }
    template <class Simulation>
    void start(const Simulation&) {
        samples.reserve(static_cast<std::size_t>(last_step / every + 2));
    }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        samples.push_back(sample_intruder(sim.particles(), intruder, sim.time(), y0, width, column));
        observe.sample(samples.back(), sim);
    }
    void save(io::checkpoint_extra& x) const { x.put("experiment.samples", flatten_samples(samples)); }
    void load(const io::checkpoint_extra& x) {
        samples = unflatten_samples(x.get_vector<double>("experiment.samples"));
    }
};

/// After every chunk: a non-finite intruder stops the run (between the health check's steps too).
struct finite_intruder {
    std::size_t intruder;
    run::schedule when() const { return run::schedule::after_every_chunk(); }
    template <class Simulation>
    void operator()(const Simulation& sim) const {
        const auto& p = sim.particles();
        if (!std::isfinite(p.position[intruder].y()) || !std::isfinite(p.velocity[intruder].y()))
            throw simulation_failure("intruder run: non-finite intruder state at step " +
                                     std::to_string(sim.step_count()));
    }
};
}  // namespace detail

/// Runs the experiment on bed `b` with the simulation type `Simulation` (any contact law and
/// integrator, box walls, the intruder's motion: see intruder_system). The bed is copied; `observe` sees each sample
/// (after a resume, only the samples taken after it). `checkpoint`: see run_checkpoint (needs an
/// integrator with checkpoint support: gear<> or odeint_rk4). The steps are run::run_to's.
template <intruder_system Simulation, class Observer = null_observer>
run_result run_experiment(const constants& ph, const bed& b, const run_settings& spec, Observer&& observe = {},
                          double surface_column = 2.0, const run_checkpoint& checkpoint = {}) {
    using profile = motion_profile_t<Simulation>;
    ph.validate();
    spec.validate();
    if (!b.has_intruder()) throw invalid_parameter("bed", "has no intruder");
    check_stroke<profile>(b, ph, spec);
    if (!checkpoint.file.empty()) require_positive("checkpoint every", checkpoint.every);

    auto sim = make_driven_simulation<Simulation>(ph, b, spec);
    const std::size_t k = b.intruder;
    const std::uint64_t steps = spec.steps();
    run_result result;
    const auto [lo, hi] = intruder_motion<profile>::reach(spec);
    result.stroke_lower = b.particles.position[k].x() + lo;
    result.stroke_upper = b.particles.position[k].x() + hi;

    run::options options;
    if (checkpoint.enabled()) {
        auto& c = options.checkpoint;
        c.file = checkpoint.file;
        c.every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(checkpoint.every / spec.dt)));
        c.resume = true;
        c.remove_at_end = true;
        c.fingerprint = checkpoint.fingerprint;
        c.prefix = "experiment";
        c.stop_requested = checkpoint.stop_requested;
    }
    options.progress = [&observe](double t, std::uint64_t step, std::uint64_t last) {
        observe.progress(t, step, last);
    };
    detail::intruder_sampler<std::remove_reference_t<Observer>> sampler{
        result.samples,      observe, k, b.particles.position[k].y(), b.width, surface_column * ph.mean_diameter,
        spec.sample_steps(), steps};
    const run::report report = run::run_to(sim, steps, options, detail::finite_intruder{k}, sampler);

    const auto& p = sim.particles();
    result.steps = steps;
    result.wall_seconds = report.wall_seconds;
    result.steps_per_second = report.steps_per_second();
    result.particle_steps_per_second = result.steps_per_second * static_cast<double>(p.size());
    if constexpr (requires { sim.integrator().statistics(); }) {
        const auto& st = sim.integrator().statistics();
        result.friction_sweeps_mean = st.mean_sweeps();
        result.friction_sweeps_most = st.most_sweeps;
        result.friction_unconverged_steps = st.unconverged_steps;
    }
    result.analysis = analyse_rise<profile>(result.samples, spec, b.particles.radius[k] + ph.mean_diameter,
                                            spec.settled_rate * ph.mean_diameter);
    return result;
}

}  // namespace talus::intruder
