// wake: the paper's claim (iii) measured. Drives the intruder on a settled bed for a few periods
// and records, at every sample, the empty area in its wake and the speed of the discs under it
// (intruder::measure_wake): a rising and a sinking case side by side show whether sinking comes
// with a large cavity within the first period. docs/figures/science/full20k/wake/README.md.

#include <talus/intruder.hpp>
#include <talus/intruder/wake.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>

#include "../common/command_line.hpp"  // one-line refusals
#include "../common/openmp_waits.hpp"
#include "../common/output_paths.hpp"  // --bed and --out checked before any work
#include "../common/progress.hpp"
#include "../common/run_lock.hpp"  // one wake per --out
#include "../common/time_step_check.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace intruder = talus::intruder;
using talus::io::format_number;

namespace {

/// Measures the wake at every sample; prints progress with an ETA every ~10 s.
struct wake_observer {
    const intruder::wake_spec& spec;
    std::size_t intruder;
    bool quiet;
    std::vector<std::vector<double>> rows;
    std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
    talus_programs::step_rate rate{};
    template <class Simulation>
    void sample(const intruder::intruder_sample& s, const Simulation& sim) {
        const auto m = intruder::measure_wake(sim.particles(), intruder, s.vx, spec);
        rows.push_back({s.t, s.x, s.y, s.rise, s.vx, s.depth, m.region_area, m.void_area, m.void_fraction, m.base_speed,
                        static_cast<double>(m.base_discs)});
    }
    void progress(double t, std::uint64_t step, std::uint64_t steps) {
        rate.update(step);
        const auto now = std::chrono::steady_clock::now();
        if (quiet || step == 0 || std::chrono::duration<double>(now - last).count() < 10.0) return;
        last = now;
        std::fprintf(stderr, "wake: t = %.4f s  %.1f %%  %.0f steps/s  ETA %s\n", t,
                     100.0 * static_cast<double>(step) / static_cast<double>(steps), rate.per_second(),
                     talus_programs::clock_text(rate.eta_seconds(steps)).c_str());
    }
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "The oscillating intruder's wake: empty area behind it and the speed of the discs under it, at every "
        "sample (the seed paper's claim iii). Writes DIR/wake.csv and DIR/summary.json.",
        "wake"};
    intruder::constants ph;
    intruder::run_settings spec;
    spec.amplitude = 4.0;
    spec.frequency = 20.0;
    spec.dt = 5e-7;
    intruder::wake_spec wake;
    std::string bed_file, out = "wake-out";
    double samples_per_period = 100.0;
    bool quiet = false, force = false;
    app.add_option("--bed", bed_file, "the settled bed (LAMMPS data file, e.g. from intruder --save-bed)")->required();
    app.add_option("--amplitude", spec.amplitude, "A [m/s] (default 4)");
    app.add_option("--frequency", spec.frequency, "f [Hz] (default 20)");
    auto* o_duration =
        app.add_option("--duration", spec.duration, "simulated time [s] (default 2/f: two drive periods)");
    app.add_option("--samples-per-period", samples_per_period, "wake measurements per period (default 100)");
    auto* o_dt = app.add_option(
        "--dt", spec.dt,
        "time step [s] (default 5e-7 for gear; verlet-implicit: 2e-5 up to 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above; docs/model.md)");
    std::string integrator = "gear";
    app.add_option("--integrator", integrator, talus_programs::integrator_help)
        ->check(CLI::IsMember(talus_programs::integrator_names))
        ->capture_default_str();
    app.add_option("--damping-time", ph.damping_time,
                   "a of the viscoelastic normal force [s] (default 1.5e-6, the paper's)");
    auto* o_length = app.add_option(
        "--length", wake.length,
        "wake region: extent behind the intruder's trailing edge [m] (default: the stroke 2A/omega, at most D)");
    app.add_option("--resolution", wake.resolution, "grid spacing of the empty-area count [m] (default 1e-3 = d/10)");
    app.add_option("--base-depth", wake.base_depth,
                   "cavity base: disc centres up to this far below the intruder [m] (default 0.02)");
    app.add_option("--threads", spec.threads, "worker threads (default 1; results do not depend on it)");
    app.add_option("--out", out,
                   "output directory (default wake-out; one wake at a time: a second one on it is refused)");
    app.add_flag("--quiet", quiet, "no progress lines");
    app.add_flag("--force", force, "run a --dt the time-step check refuses (warned)");
    talus_programs::add_version_flag(app, "wake");
    if (const auto code = talus_programs::parse_or_exit_code(app, argc, argv, "wake")) return *code;
    try {
        if (integrator == "verlet-implicit" && o_dt->count() == 0)
            spec.dt = talus_programs::implicit_friction_dt(spec.amplitude);
        if (!(samples_per_period >= 1.0) || !std::isfinite(samples_per_period))
            throw talus::invalid_parameter("--samples-per-period", "must be at least 1");
        talus::require_positive("--length", wake.length);
        talus::require_positive("--resolution", wake.resolution);
        talus::require_positive("--base-depth", wake.base_depth);
        talus::require_positive("--frequency", spec.frequency);
        if (o_duration->count() == 0) spec.duration = 2.0 / spec.frequency;
        talus::require_positive("--duration", spec.duration);
        const double periods = spec.duration * spec.frequency;
        if (periods > 1e4)  // every sample is kept in memory
            throw talus::invalid_parameter(
                "--duration",
                format_number(spec.duration) + " s is " + format_number(periods) + " drive periods, more than 10000");
        spec.sample_every = std::max(spec.dt, 1.0 / (spec.frequency * samples_per_period));
        spec.initial_window = spec.duration;
        spec.validate();
        ph.validate();
        talus_programs::prefer_bounded_spinning(spec.threads, argv);  // before anything is written
        talus_programs::check_input_file("--bed", bed_file);
        intruder::bed b;
        try {
            b = intruder::load_bed(bed_file);
        } catch (const talus::invalid_parameter& e) {
            throw talus::invalid_parameter("--bed", e.what());
        }
        intruder::check_stroke(b, ph, spec);
        const auto notes =
            integrator == "verlet-implicit"
                ? talus_programs::check_time_step<intruder::implicit_friction_simulation>(ph, b, spec.dt,
                                                                                          spec.amplitude, force)
                : talus_programs::check_time_step<intruder::paper_simulation>(ph, b, spec.dt, spec.amplitude, force);
        for (const auto& note : notes) std::fprintf(stderr, "wake: %s\n", note.c_str());
        if (o_length->count() == 0)
            wake.length = std::min(2.0 * b.particles.radius[b.intruder],
                                   2.0 * std::abs(spec.amplitude) / spec.angular_frequency());
        wake.left = 0.0;
        wake.right = b.width;
        {  // measure_wake's grid (the region is at most R + length by 2R), checked before the run
            const double radius = b.particles.radius[b.intruder];
            const double cells =
                std::ceil((radius + wake.length) / wake.resolution) * std::ceil(2.0 * radius / wake.resolution);
            if (!(cells <= 5e7))
                throw talus::invalid_parameter(
                    "--resolution", format_number(wake.resolution) + " m is too fine: the wake region (" +
                                        format_number(radius + wake.length) + " m by " + format_number(2.0 * radius) +
                                        " m) would have more than 5e+07 cells");
        }
        talus_programs::prepare_output_directory("--out", out);
        std::string holder;
        const auto lock = talus_programs::directory_lock::try_acquire(out, holder);
        if (!lock) throw talus::invalid_parameter("--out", talus_programs::locked_message(out, holder));
        if (!quiet)
            std::fprintf(stderr, "wake: A = %s m/s, f = %s Hz, %s periods on %zu discs (%s)\n",
                         format_number(spec.amplitude).c_str(), format_number(spec.frequency).c_str(),
                         format_number(periods).c_str(), b.particles.size() - 1, bed_file.c_str());
        wake_observer observe{wake, b.intruder, quiet, {}};
        const auto r = integrator == "verlet-implicit"
                           ? intruder::run_experiment<intruder::implicit_friction_simulation>(ph, b, spec, observe)
                           : intruder::run_experiment<intruder::paper_simulation>(ph, b, spec, observe);
        talus::io::write_csv(fs::path(out) / "wake.csv",
                             {"t", "x", "y", "rise", "vx", "depth", "region_area", "void_area", "void_fraction",
                              "base_speed", "base_discs"},
                             observe.rows);
        // The first-period peak against the bed at rest (t = 0), the numbers the claim is about.
        double peak_void = 0.0, peak_base = 0.0;
        for (const auto& row : observe.rows)
            if (row[0] <= 1.0 / spec.frequency * (1 + 1e-9))
                peak_void = std::max(peak_void, row[8]), peak_base = std::max(peak_base, row[9]);
        const double intruder_area = std::numbers::pi * std::pow(b.particles.radius[b.intruder], 2);
        nlohmann::json j{{"program", "wake"},
                         {"bed", bed_file},
                         {"particles", b.particles.size() - 1},
                         {"amplitude", spec.amplitude},
                         {"frequency", spec.frequency},
                         {"A_omega", spec.amplitude * spec.angular_frequency()},
                         {"duration", spec.duration},
                         {"periods", periods},
                         {"dt", spec.dt},
                         {"damping_time", ph.damping_time},
                         {"wake_length", wake.length},
                         {"resolution", wake.resolution},
                         {"void_fraction_at_rest", observe.rows.front()[8]},
                         {"first_period_peak_void_fraction", peak_void},
                         {"first_period_peak_excess_void_over_intruder_area",
                          (peak_void - observe.rows.front()[8]) * observe.rows.front()[6] / intruder_area},
                         {"first_period_peak_base_speed", peak_base},
                         {"rise", r.analysis.final_rise},
                         {"rise_rate", r.analysis.initial_rise_rate},
                         {"wall_time", r.wall_seconds}};
        talus::io::write_file_atomically(fs::path(out) / "summary.json", j.dump(2) + "\n");
        if (!quiet)
            std::fprintf(
                stderr,
                "wake: void fraction at rest %.3f, first-period peak %.3f; base speed peak %.3f m/s; rise %.2f d -> %s/wake.csv\n",
                observe.rows.front()[8], peak_void, peak_base, r.analysis.final_rise / ph.mean_diameter, out.c_str());
        return 0;
    } catch (const talus::invalid_parameter& e) {
        std::cerr << "wake: " << talus_programs::with_flag(app, e) << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "wake: error: " << e.what() << "\n";
        return 1;
    }
}
