#pragma once
// Observers (run/concepts.hpp) that programs compose: a ParaView series, a LAMMPS dump, the last
// good state of a blown-up run. Each one that writes as the run goes keeps what a checkpoint needs
// to continue its file byte for byte after a resume.

#include <talus/io/checkpoint.hpp>
#include <talus/io/lammps_dump.hpp>
#include <talus/io/vtk.hpp>
#include <talus/run/concepts.hpp>

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace talus::run {

/// A ParaView series (io::vtk_series: `<dir>/vtk/<name>_<frame>.vtp` and `<dir>/<name>.pvd`), a
/// frame every `every` steps and at the last step. Its checkpoint record: the frames' times.
/// `every` = 0: it writes nothing (a program composes it whether or not frames were asked for).
class vtk_series_observer {
public:
    vtk_series_observer(std::filesystem::path directory, std::uint64_t every, std::string name = "particles",
                        io::vtk_options options = {}, std::string record = "vtk.times")
        : directory_(std::move(directory)),
          name_(std::move(name)),
          record_(std::move(record)),
          options_(options),
          every_(every) {}

    schedule when() const { return schedule::every_n(every_); }
    /// A fresh series, unless load() continued one.
    template <class Simulation>
    void start(const Simulation&) {
        if (every_ != 0 && !series_) series_.emplace(directory_, name_, options_);
    }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        series_->write_frame(sim.particles(), sim.time());
    }
    void save(io::checkpoint_extra& x) const {
        std::vector<double> times;
        if (series_)
            for (const auto& f : series_->frames()) times.push_back(f.time);
        x.put(record_, times);
    }
    /// Continues the series of the checkpoint's run: later frames are numbered after its frames.
    void load(const io::checkpoint_extra& x) {
        std::vector<io::vtk_frame> frames;
        for (double t : x.get_vector<double>(record_)) {
            char number[32];
            std::snprintf(number, sizeof number, "_%06zu.vtp", frames.size());
            frames.push_back({t, "vtk/" + name_ + number});
        }
        if (every_ != 0) series_.emplace(directory_, name_, options_, std::move(frames));
    }
    /// The frames written so far (none before the run starts).
    std::vector<io::vtk_frame> frames() const { return series_ ? series_->frames() : std::vector<io::vtk_frame>{}; }

private:
    std::filesystem::path directory_;
    std::string name_, record_;
    io::vtk_options options_;
    std::uint64_t every_;
    std::optional<io::vtk_series> series_;
};

/// A LAMMPS dump (io::lammps_dump_writer, resumable: `<file>.partial` until the run completes), a
/// frame every `every` steps and at the last step, timestep = the step count. Its checkpoint
/// records: `<record>_bytes` and `<record>_frames`, where a resume cuts the partial file back to.
/// `every` = 0: it writes nothing (its records are zeros).
class lammps_dump_observer {
public:
    lammps_dump_observer(std::filesystem::path file, std::uint64_t every, std::vector<int> type_of_material,
                         std::array<double, 3> lower, std::array<double, 3> upper, std::string record = "dump",
                         io::lammps_dump_options options = {})
        : file_(std::move(file)),
          record_(std::move(record)),
          types_(std::move(type_of_material)),
          lower_(lower),
          upper_(upper),
          options_(std::move(options)),
          every_(every) {}

    schedule when() const { return schedule::every_n(every_); }
    /// A fresh dump, unless load() continued one.
    template <class Simulation>
    void start(const Simulation&) {
        if (every_ != 0 && !writer_)
            writer_.emplace(io::lammps_dump_writer::resumable(file_, types_, lower_, upper_, options_));
    }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        writer_->write_frame(static_cast<std::int64_t>(sim.step_count()), sim.time(), sim.particles());
    }
    /// The complete file appears (atomically).
    template <class Simulation>
    void finish(const Simulation&) {
        if (writer_) writer_->finish();
    }
    void save(io::checkpoint_extra& x) {
        x.put(record_ + "_bytes", writer_ ? writer_->durable_size() : std::uint64_t{0});
        x.put(record_ + "_frames", static_cast<std::uint64_t>(writer_ ? writer_->frames() : 0));
    }
    /// Continues the partial file of the checkpoint's run; throws std::runtime_error when it is
    /// missing or shorter than the checkpoint says.
    void load(const io::checkpoint_extra& x) {
        const auto bytes = x.get<std::uint64_t>(record_ + "_bytes");
        const auto frames = x.get<std::uint64_t>(record_ + "_frames");
        if (every_ != 0)
            writer_.emplace(io::lammps_dump_writer::resume(file_, types_, lower_, upper_, bytes,
                                                           static_cast<std::size_t>(frames), options_));
    }

private:
    std::filesystem::path file_;
    std::string record_;
    std::vector<int> types_;
    std::array<double, 3> lower_, upper_;
    io::lammps_dump_options options_;
    std::uint64_t every_;
    std::optional<io::lammps_dump_writer> writer_;
};

/// The blow-up record: when the steps fail (a simulation_failure, e.g. from the health check),
/// writes the last good state (the end of the chunk before) as one .vtp file and keeps its step
/// and time for the program's message. Never called otherwise.
class last_good_vtp {
public:
    explicit last_good_vtp(std::filesystem::path file) : file_(std::move(file)) {}

    schedule when() const { return {}; }
    template <class Simulation>
    void operator()(const Simulation&) {}
    template <class Simulation>
    void failed(const Simulation& last_good) {
        io::write_vtp(file_, last_good.particles(), last_good.time());
        step_ = last_good.step_count();
        time_ = last_good.time();
    }

    const std::filesystem::path& file() const noexcept { return file_; }
    bool written() const noexcept { return step_.has_value(); }
    std::uint64_t step() const { return step_.value(); }
    double time() const noexcept { return time_; }

private:
    std::filesystem::path file_;
    std::optional<std::uint64_t> step_;
    double time_ = 0.0;
};

}  // namespace talus::run
