#pragma once
// LAMMPS text dumps ("dump custom" layout), readable by OVITO and by LAMMPS's `read_dump`/`rerun`:
//
//     ITEM: TIMESTEP
//     <step>
//     ITEM: TIME                      (optional: the simulated time in s)
//     <t>
//     ITEM: NUMBER OF ATOMS
//     <N>
//     ITEM: BOX BOUNDS ff fm pp
//     <xlo> <xhi>
//     <ylo> <yhi>
//     <zlo> <zhi>
//     ITEM: ATOMS id type x y z vx vy vz radius mass omegax omegay omegaz fx fy fz tqx tqy tqz
//     ...
//
// Atom id = particle id + 1 and type = type_of_material[material], as in lammps_data.hpp, so a
// dump lines up with a data file written from the same particles. Column names are the ones
// LAMMPS and OVITO map to their properties (Position, Velocity, Radius, Mass, Angular Velocity,
// Force, Torque). Numbers are exact (shortest round-trip text).

#include <talus/core/error.hpp>
#include <talus/core/particles.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>
#include <talus/io/particle_fields.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace talus::io {

/// How a dump frame is labelled: boundary flags as LAMMPS prints them, and whether to add the
/// `ITEM: TIME` block (LAMMPS's `dump_modify time yes`).
struct lammps_dump_options {
    std::string boundary = "ff fm pp";  ///< talus beds: fixed side walls, floor, free top, periodic z
    bool write_time = false;            ///< off: Debian's LAMMPS (29 Sep 2021) read_dump refuses the TIME item
};

/// The ATOMS columns written, in order.
inline const std::vector<std::string>& lammps_dump_columns() {
    static const std::vector<std::string> columns = {"id", "type",   "x",    "y",      "z",      "vx",     "vy",
                                                     "vz", "radius", "mass", "omegax", "omegay", "omegaz", "fx",
                                                     "fy", "fz",     "tqx",  "tqy",    "tqz"};
    return columns;
}

/// Writes one dump frame of `p` to `out`.
template <class Space>
void write_lammps_dump_frame(std::ostream& out, std::int64_t timestep, double time, const particle_set<Space>& p,
                             const std::array<double, 3>& lower, const std::array<double, 3>& upper,
                             const std::vector<int>& type_of_material, const lammps_dump_options& options = {}) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.material[i] >= type_of_material.size()) {
            throw invalid_parameter("type_of_material", "has no LAMMPS type for material " +
                                                            std::to_string(p.material[i]) + " of particle " +
                                                            std::to_string(i));
        }
    }
    out << "ITEM: TIMESTEP\n" << timestep << '\n';
    if (options.write_time) {
        out << "ITEM: TIME\n";
        write_number(out, time);
        out << '\n';
    }
    out << "ITEM: NUMBER OF ATOMS\n" << p.size() << "\nITEM: BOX BOUNDS " << options.boundary << '\n';
    for (int c = 0; c < 3; ++c) {
        write_number(out, lower[c]);
        out << ' ';
        write_number(out, upper[c]);
        out << '\n';
    }
    out << "ITEM: ATOMS";
    for (const auto& c : lammps_dump_columns()) out << ' ' << c;
    out << '\n';
    const auto put = [&out](const Eigen::Vector3d& v) {
        for (int c = 0; c < 3; ++c) {
            out << ' ';
            write_number(out, v[c]);
        }
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
        out << static_cast<std::uint64_t>(p.id[i]) + 1 << ' ' << type_of_material[p.material[i]];
        put(detail::as_3d(p.position[i]));
        put(detail::as_3d(p.velocity[i]));
        out << ' ';
        write_number(out, p.radius[i]);
        out << ' ';
        write_number(out, p.mass[i]);
        put(detail::as_3d(p.angular_velocity[i]));
        put(detail::as_3d(p.force[i]));
        put(detail::as_3d(p.torque[i]));
        out << '\n';
    }
}

/// Streams dump frames into one file that appears atomically at finish() (or stays as
/// "<path>.partial" for a resumable writer; see atomic_output_file).
class lammps_dump_writer {
public:
    lammps_dump_writer(const std::filesystem::path& path, std::vector<int> type_of_material,
                       std::array<double, 3> lower, std::array<double, 3> upper, lammps_dump_options options = {})
        : lammps_dump_writer(atomic_output_file(path), std::move(type_of_material), lower, upper, std::move(options),
                             0) {}

    static lammps_dump_writer resumable(const std::filesystem::path& path, std::vector<int> type_of_material,
                                        std::array<double, 3> lower, std::array<double, 3> upper,
                                        lammps_dump_options options = {}) {
        return lammps_dump_writer(atomic_output_file::resumable(path), std::move(type_of_material), lower, upper,
                                  std::move(options), 0);
    }
    /// Continues an interrupted resumable dump cut back to `size` bytes holding `frames` frames.
    static lammps_dump_writer resume(const std::filesystem::path& path, std::vector<int> type_of_material,
                                     std::array<double, 3> lower, std::array<double, 3> upper, std::uint64_t size,
                                     std::size_t frames, lammps_dump_options options = {}) {
        return lammps_dump_writer(atomic_output_file::resume(path, size), std::move(type_of_material), lower, upper,
                                  std::move(options), frames);
    }

    /// Appends a frame. The box may change between frames (pass it here) or stay the constructor's.
    template <class Space>
    void write_frame(std::int64_t timestep, double time, const particle_set<Space>& p) {
        write_frame(timestep, time, p, lower_, upper_);
    }
    template <class Space>
    void write_frame(std::int64_t timestep, double time, const particle_set<Space>& p,
                     const std::array<double, 3>& lower, const std::array<double, 3>& upper) {
        write_lammps_dump_frame(file_.stream(), timestep, time, p, lower, upper, type_of_material_, options_);
        ++frames_;
    }

    std::size_t frames() const noexcept { return frames_; }
    void flush() { file_.flush(); }
    std::uint64_t durable_size() { return file_.durable_size(); }
    void finish() { file_.commit(); }
    bool finished() const noexcept { return !file_.is_open(); }

private:
    lammps_dump_writer(atomic_output_file file, std::vector<int> type_of_material, std::array<double, 3> lower,
                       std::array<double, 3> upper, lammps_dump_options options, std::size_t frames)
        : file_(std::move(file)),
          type_of_material_(std::move(type_of_material)),
          lower_(lower),
          upper_(upper),
          options_(std::move(options)),
          frames_(frames) {}

    atomic_output_file file_;
    std::vector<int> type_of_material_;
    std::array<double, 3> lower_, upper_;
    lammps_dump_options options_;
    std::size_t frames_ = 0;
};

}  // namespace talus::io
