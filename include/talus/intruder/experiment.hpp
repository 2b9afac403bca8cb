#pragma once
// The experiment: a prepared bed, the intruder driven horizontally (the paper's v_x = A sin(2 pi f t),
// or a one-way drag; y and rotation free: motion.hpp), sampled by an observer, its rise analysed
// (analysis.hpp). Definitions: docs/intruder.md. The steps, checkpoints and
// stop requests are the framework runner's (run/runner.hpp).

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/intruder/analysis.hpp>
#include <talus/intruder/bed.hpp>
#include <talus/intruder/motion.hpp>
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
