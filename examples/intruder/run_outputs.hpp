#pragma once
// What the intruder program's run writes and checks beside the library's run: the time-step check,
// the run's fingerprint, the trajectory and the bed snapshots as observers of talus::run::run_to.
// Streamed files go to "<file>.partial" and are cut back to the length a checkpoint stored, so a
// resumed run writes the same bytes (docs/robustness.md).

#include <talus/core/hash.hpp>
#include <talus/intruder.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>
#include <talus/io/vtk.hpp>
#include <talus/run/observers.hpp>
#include <talus/run/runner.hpp>
#include <talus/theory/time_step.hpp>

#include "../common/interrupt.hpp"        // checkpoint and stop on SIGINT, SIGTERM, SIGHUP
#include "../common/time_step_check.hpp"  // the time-step check, shared with phase_diagram

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace intruder_robust {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;

/// The time-step check against the bed (examples/common/time_step_check.hpp): refuses (exit 2) a
/// dt not shorter than the shortest contact, and one with fewer than 50 steps per contact unless
/// --force; warns about the integrator's damping stability limit. Returns the warning lines.
template <class Simulation>
std::vector<std::string> check_time_step(const intruder::constants& ph, const intruder::bed& b,
                                         const intruder::run_settings& spec, bool force) {
    return talus_programs::check_time_step<Simulation>(
        ph, b, spec.dt, intruder::intruder_motion<intruder::motion_profile_t<Simulation>>::peak_speed(spec), force);
}

/// FNV-1a of the bed's position and radius bytes: a resume against another bed is refused even
/// when its size, width and intruder index agree.
inline std::uint64_t bed_checksum(const intruder::bed& b) {
    const auto& p = b.particles;
    std::string bytes(reinterpret_cast<const char*>(p.position.data()), p.position.size() * sizeof(p.position[0]));
    bytes.append(reinterpret_cast<const char*>(p.radius.data()), p.radius.size() * sizeof(double));
    return talus::fnv1a64(bytes);
}

/// What identifies a run's outputs: a checkpoint is resumed only by the same run (of the same motion).
inline std::string fingerprint(const char* motion, const intruder::run_settings& spec, const intruder::bed& b,
                               const options& o, int snapshots) {
    char bed[24];
    std::snprintf(bed, sizeof bed, " bed=%016llx", static_cast<unsigned long long>(bed_checksum(b)));
    std::string f = std::string("v3 ") + motion + bed;
    for (double v :
         {spec.amplitude, spec.frequency, spec.speed, spec.ramp_time, spec.duration, spec.dt, spec.sample_every,
          b.width, o.vtk_every.value_or(0.0), o.dump_every.value_or(0.0), static_cast<double>(b.intruder),
          static_cast<double>(b.particles.size()), static_cast<double>(snapshots)}) {
        f += ' ';
        f += talus::io::format_number(v);
    }
    return f;
}

/// Steps of the bed snapshots for the pictures: `count`, evenly spaced over the run, on samples.
inline std::vector<std::uint64_t> snapshot_steps(const intruder::run_settings& drive, int count) {
    std::vector<std::uint64_t> out;
    const std::uint64_t steps = drive.steps(), every = drive.sample_steps();
    for (int k = 0; k < count; ++k) {
        const double fraction = count == 1 ? 0.0 : static_cast<double>(k) / (count - 1);
        std::uint64_t step = static_cast<std::uint64_t>(
                                 std::llround(fraction * static_cast<double>(steps) / static_cast<double>(every))) *
                             every;
        if (step > steps || k == count - 1) step = steps;
        if (out.empty() || step > out.back()) out.push_back(step);
    }
    return out;
}

/// Writes OUT/snapshots/snapshot_KK.csv: the discs around the intruder's path `reach` (the range of
/// x(t) - x(0)).
inline void write_snapshot(const fs::path& out, const intruder::bed& b, const intruder::constants& ph,
                           std::pair<double, double> reach, const talus::particle_set<talus::space2>& p,
                           std::size_t k) {
    const double d = ph.mean_diameter, R = b.particles.radius[b.intruder];
    const auto [lo, hi] = reach;
    const double x0 = b.particles.position[b.intruder].x(), y0 = b.particles.position[b.intruder].y();
    const std::array<double, 3> window{x0 + lo - R - 15.0 * d, x0 + hi + R + 15.0 * d, y0 - R - 15.0 * d};
    std::vector<std::vector<double>> rows;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& x = p.position[i];
        if (x.x() < window[0] || x.x() > window[1] || x.y() < window[2]) continue;
        rows.push_back({static_cast<double>(p.id[i]), x.x(), x.y(), p.radius[i],
                        p.material[i] == intruder::intruder_material ? 1.0 : 0.0, p.velocity[i].x(),
                        p.velocity[i].y()});
    }
    char name[48];
    std::snprintf(name, sizeof name, "snapshot_%02zu.csv", k);
    fs::create_directories(out / "snapshots");
    talus::io::write_csv(out / "snapshots" / name, {"id", "x", "y", "radius", "intruder", "vx", "vy"}, rows);
}

/// The samples, each also a row of OUT/trajectory.csv (resumable: "<file>.partial" until the run
/// completes), every sample step and at the last; with the stream's length for a checkpoint.
class trajectory_recorder {
public:
    trajectory_recorder(std::vector<intruder::intruder_sample>& samples, fs::path file, std::size_t intruder, double y0,
                        double width, double column, std::uint64_t every)
        : samples_(samples),
          file_(std::move(file)),
          intruder_(intruder),
          y0_(y0),
          width_(width),
          column_(column),
          every_(every) {}

    talus::run::schedule when() const { return talus::run::schedule::every_n(every_); }
    template <class Simulation>
    void start(const Simulation&) {
        if (writer_) return;  // continued by load()
        talus::io::remove_stale_temporaries(file_);
        writer_.emplace(talus::io::csv_writer::resumable(file_, intruder::sample_columns()));
    }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        samples_.push_back(intruder::sample_intruder(sim.particles(), intruder_, sim.time(), y0_, width_, column_));
        writer_->row(intruder::sample_values(samples_.back()));
    }
    template <class Simulation>
    void finish(const Simulation&) {
        writer_->finish();
    }
    void save(talus::io::checkpoint_extra& x) {
        x.put("intruder.samples", intruder::flatten_samples(samples_));
        x.put("intruder.trajectory_bytes", writer_->durable_size());
    }
    void load(const talus::io::checkpoint_extra& x) {
        auto samples = intruder::unflatten_samples(x.get_vector<double>("intruder.samples"));
        const auto bytes = x.get<std::uint64_t>("intruder.trajectory_bytes");
        writer_.emplace(talus::io::csv_writer::resume(file_, intruder::sample_columns(), bytes, samples.size()));
        samples_ = std::move(samples);
    }

private:
    std::vector<intruder::intruder_sample>& samples_;
    fs::path file_;
    std::size_t intruder_;
    double y0_, width_, column_;
    std::uint64_t every_;
    std::optional<talus::io::csv_writer> writer_;
};

/// The bed snapshots for the pictures (write_snapshot) at their steps, and OUT/snapshots/index.csv
/// at the end; which were written is its checkpoint state.
class snapshot_recorder {
public:
    snapshot_recorder(const fs::path& out, const intruder::bed& b, const intruder::constants& ph,
                      std::pair<double, double> reach, std::vector<std::uint64_t> steps)
        : out_(out), bed_(b), physics_(ph), reach_(reach), steps_(std::move(steps)) {}

    talus::run::schedule when() const { return talus::run::schedule::at_steps(steps_); }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        write_snapshot(out_, bed_, physics_, reach_, sim.particles(), next_);
        index_.push_back({static_cast<double>(next_), sim.time(), static_cast<double>(sim.step_count())});
        ++next_;
    }
    template <class Simulation>
    void finish(const Simulation&) {
        if (index_.empty()) return;
        std::string index = "k,t,step\n";  // k and step as integers
        for (const auto& r : index_)
            index += std::to_string(std::llround(r[0])) + "," + talus::io::format_number(r[1]) + "," +
                     std::to_string(std::llround(r[2])) + "\n";
        talus::io::write_file_atomically(out_ / "snapshots" / "index.csv", index);
    }
    void save(talus::io::checkpoint_extra& x) const {
        x.put("intruder.next_snapshot", static_cast<std::uint64_t>(next_));
        std::vector<double> flat;
        for (const auto& r : index_) flat.insert(flat.end(), r.begin(), r.end());
        x.put("intruder.snapshot_index", flat);
    }
    void load(const talus::io::checkpoint_extra& x) {
        const auto next = x.get<std::uint64_t>("intruder.next_snapshot");
        const auto flat = x.get_vector<double>("intruder.snapshot_index");
        index_.clear();
        for (std::size_t r = 0; r + 3 <= flat.size(); r += 3) index_.push_back({flat[r], flat[r + 1], flat[r + 2]});
        next_ = static_cast<std::size_t>(next);
    }

private:
    fs::path out_;
    const intruder::bed& bed_;
    const intruder::constants& physics_;
    std::pair<double, double> reach_;
    std::vector<std::uint64_t> steps_;
    std::size_t next_ = 0;
    std::vector<std::array<double, 3>> index_;
};

}  // namespace intruder_robust
