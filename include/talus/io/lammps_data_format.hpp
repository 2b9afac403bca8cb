#pragma once
// LAMMPS data files (atom_style sphere): how a settled bed is saved, reloaded, and handed to LAMMPS.
//
// Layout written (read by LAMMPS `read_data` with `atom_style sphere`):
//
//     <title>
//     # talus lammps_data 1: atom_style sphere, units si
//     <N> atoms
//     <T> atom types
//     <xlo> <xhi> xlo xhi
//     <ylo> <yhi> ylo yhi
//     <zlo> <zhi> zlo zhi
//     Atoms # sphere
//     <id> <type> <diameter> <density> <x> <y> <z> 0 0 0
//     Velocities
//     <id> <vx> <vy> <vz> <wx> <wy> <wz>
//     # talus end: fnv1a64 <16 hex digits> over all bytes above this line
//
// Numbers are the shortest text that parses back to the same double, so a write/read round trip
// is bit-identical. The two "# talus" comment lines (ignored by LAMMPS) mark the file as ours: when
// the first is present the reader insists on the second and its checksum, which catches truncation
// and corruption anywhere in the file. Files without them (e.g. from LAMMPS `write_data`) are read
// with the structural checks alone.
//
// Mass convention. LAMMPS (checked with Debian's lmp 20220106, units si, dimension 2, atom_style
// sphere) sets mass = density * 4/3 pi r^3 from a data file, also in 2D: a 2D simulation does not
// switch to the disc area. talus's body::sphere uses the same m = 4/3 pi r^3 rho and I = 2/5 m r^2,
// so the density column is a real density and LAMMPS computes the same masses.
//
// Reading: lammps_data_read.hpp; writing and the conversions to and from particles: lammps_data.hpp.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/particles.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace talus::io {

/// One atom of a LAMMPS atom_style sphere data file (SI units). `id` >= 1, `type` in 1..atom_types.
struct lammps_atom {
    std::uint32_t id;
    int type;
    double diameter;
    double density;
    Eigen::Vector3d position;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
    std::array<int, 3> image{};  ///< LAMMPS image flags (periodic wraps); 0 for talus beds
    std::size_t line = 0;        ///< its line in the file read (for messages); 0 when not read
};

/// A LAMMPS data file: title line, orthogonal box [lower, upper), atom types, atoms.
struct lammps_data {
    std::string title;
    std::array<double, 3> lower{}, upper{};
    int atom_types = 2;
    std::vector<lammps_atom> atoms;
};

/// The talus convention for types in beds: 1 = bed disc, 2 = intruder.
inline constexpr int lammps_type_bed = 1;
inline constexpr int lammps_type_intruder = 2;

namespace detail {

inline constexpr std::string_view lammps_data_marker = "# talus lammps_data 1";
inline constexpr std::string_view lammps_data_footer = "# talus end: fnv1a64 ";
inline constexpr std::string_view lammps_data_footer_tail = " over all bytes above this line";

/// Sphere volume exactly as body_model{body::sphere}.mass evaluates it (same operation order), so
/// that density * volume reproduces a mass bit for bit.
inline double sphere_mass(double radius, double density) {
    return body_model{}.mass(radius, density);
}

/// A density d for which sphere_mass(radius, d) == mass exactly when one exists near mass/V
/// (always, for a mass that was computed as sphere_mass(radius, rho)); else the nearest.
inline double density_for_mass(double radius, double mass) {
    const double estimate = mass / sphere_mass(radius, 1.0);
    double best = estimate;
    double best_error = std::abs(sphere_mass(radius, estimate) - mass);
    double up = estimate, down = estimate;
    for (int step = 0; step < 64 && best_error != 0.0; ++step) {
        up = std::nextafter(up, std::numeric_limits<double>::infinity());
        down = std::nextafter(down, 0.0);
        for (double candidate : {up, down}) {
            const double error = std::abs(sphere_mass(radius, candidate) - mass);
            if (error < best_error) {
                best = candidate;
                best_error = error;
            }
        }
    }
    return best;
}

inline void check_box(const lammps_data& d, const std::string& where) {
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(d.lower[c]) || !std::isfinite(d.upper[c]) || !(d.lower[c] < d.upper[c])) {
            throw invalid_parameter(where, std::string("box bounds ") + "xyz"[c] + "lo < " + "xyz"[c] +
                                               "hi must be finite and increasing, got " + format_number(d.lower[c]) +
                                               " " + format_number(d.upper[c]));
        }
    }
}

inline bool inside_box(const lammps_data& d, const Eigen::Vector3d& x) {
    for (int c = 0; c < 3; ++c) {
        if (!(x[c] >= d.lower[c] && x[c] <= d.upper[c])) return false;
    }
    return true;
}

}  // namespace detail

}  // namespace talus::io
