#pragma once
// LAMMPS data files (atom_style sphere): how a settled bed is saved, reloaded, and handed to LAMMPS.
// The layout and the mass convention: lammps_data_format.hpp; reading: lammps_data_read.hpp; here
// writing, and the conversions to and from particles.

#include <talus/core/error.hpp>
#include <talus/core/hash.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/space.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/lammps_data_format.hpp>
#include <talus/io/lammps_data_read.hpp>
#include <talus/io/number_format.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace talus::io {

namespace detail {

inline void write_vector(std::ostream& out, const Eigen::Vector3d& v) {
    for (int c = 0; c < 3; ++c) {
        out << ' ';
        write_number(out, v[c]);
    }
}

}  // namespace detail

/// Writes `data` to `path` atomically (temporary file, fsync, rename) in the layout of
/// lammps_data_format.hpp, with a Velocities section and the talus checksum. Throws
/// talus::invalid_parameter naming the file for data LAMMPS would refuse (bad box, atom outside
/// it, duplicate id, bad type, non-positive diameter or density, non-finite values) and
/// std::runtime_error for I/O failures.
inline void write_lammps_data(const std::filesystem::path& path, const lammps_data& data) {
    const std::string where = path.string();
    detail::check_box(data, where + ": box");
    if (data.atom_types < 1) throw invalid_parameter(where + ": atom_types", "must be at least 1");
    if (data.title.find('\n') != std::string::npos || data.title.find('\r') != std::string::npos) {
        throw invalid_parameter(where + ": title", "must be one line");
    }
    {
        std::vector<std::uint32_t> ids;
        ids.reserve(data.atoms.size());
        for (const auto& a : data.atoms) {
            const std::string atom = where + ": atom " + std::to_string(a.id);
            if (a.id == 0) throw invalid_parameter(where + ": atom id", "LAMMPS atom ids start at 1, got 0");
            require_integer_in_range(atom + " type", a.type, 1, static_cast<long long>(data.atom_types));
            require_positive(atom + " diameter", a.diameter);
            require_positive(atom + " density", a.density);
            if (!a.position.allFinite() || !a.velocity.allFinite() || !a.angular_velocity.allFinite()) {
                throw invalid_parameter(atom, "position, velocity and angular velocity must be finite");
            }
            if (!detail::inside_box(data, a.position)) {
                throw invalid_parameter(atom + " position", "lies outside the box (LAMMPS would lose the atom)");
            }
            ids.push_back(a.id);
        }
        std::sort(ids.begin(), ids.end());
        const auto duplicate = std::adjacent_find(ids.begin(), ids.end());
        if (duplicate != ids.end())
            throw invalid_parameter(where + ": atom id", "duplicate id " + std::to_string(*duplicate));
    }

    std::ostringstream body;
    body << (data.title.empty() ? std::string("LAMMPS data file written by talus") : data.title) << '\n'
         << detail::lammps_data_marker << ": atom_style sphere, units si\n\n"
         << data.atoms.size() << " atoms\n"
         << data.atom_types << " atom types\n\n";
    const char* axis_names[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    for (int c = 0; c < 3; ++c) {
        write_number(body, data.lower[c]);
        body << ' ';
        write_number(body, data.upper[c]);
        body << ' ' << axis_names[c] << '\n';
    }
    body << "\nAtoms # sphere\n\n";
    for (const auto& a : data.atoms) {
        body << a.id << ' ' << a.type << ' ';
        write_number(body, a.diameter);
        body << ' ';
        write_number(body, a.density);
        detail::write_vector(body, a.position);
        body << ' ' << a.image[0] << ' ' << a.image[1] << ' ' << a.image[2] << '\n';
    }
    body << "\nVelocities\n\n";
    for (const auto& a : data.atoms) {
        body << a.id;
        detail::write_vector(body, a.velocity);
        detail::write_vector(body, a.angular_velocity);
        body << '\n';
    }
    body << '\n';
    const std::string text = std::move(body).str();
    const std::string footer = std::string(detail::lammps_data_footer) + hex16(fnv1a64(text)) +
                               std::string(detail::lammps_data_footer_tail) + '\n';
    write_atomically(path, [&](std::ostream& out) {
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.write(footer.data(), static_cast<std::streamsize>(footer.size()));
    });
}

/// Converts particles to a data file: atom id = particle id + 1, type = type_of_material[material]
/// (type_of_material[m] is the LAMMPS type of material index m; talus beds use 1 = bed disc,
/// 2 = intruder). 2D vectors get z = 0 and the angular velocity becomes (0, 0, w). The density
/// written is the one for which LAMMPS's (and talus's) m = 4/3 pi r^3 rho gives back exactly the
/// particle's mass; the inertia is not stored (LAMMPS and append_particles use 2/5 m r^2), nor the
/// integrated angle.
template <class Space>
lammps_data to_lammps_data(const particle_set<Space>& p, std::array<double, 3> lower, std::array<double, 3> upper,
                           const std::vector<int>& type_of_material) {
    lammps_data data;
    data.lower = lower;
    data.upper = upper;
    data.atom_types = 0;
    for (int t : type_of_material) {
        if (t < 1)
            throw invalid_parameter("type_of_material", "LAMMPS atom types start at 1, got " + std::to_string(t));
        data.atom_types = std::max(data.atom_types, t);
    }
    data.atom_types = std::max(data.atom_types, 1);
    data.atoms.reserve(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.material[i] >= type_of_material.size()) {
            throw invalid_parameter("type_of_material", "has no LAMMPS type for material " +
                                                            std::to_string(p.material[i]) + " of particle " +
                                                            std::to_string(i));
        }
        if (p.id[i] == std::numeric_limits<std::uint32_t>::max()) {
            throw invalid_parameter("particle id", "too large for a LAMMPS atom id");
        }
        lammps_atom a{};
        a.id = p.id[i] + 1;
        a.type = type_of_material[p.material[i]];
        a.diameter = 2.0 * p.radius[i];
        a.density = detail::density_for_mass(p.radius[i], p.mass[i]);
        if constexpr (Space::dim == 2) {
            a.position = Eigen::Vector3d(p.position[i].x(), p.position[i].y(), 0.0);
            a.velocity = Eigen::Vector3d(p.velocity[i].x(), p.velocity[i].y(), 0.0);
            a.angular_velocity = Eigen::Vector3d(0.0, 0.0, p.angular_velocity[i]);
        } else {
            a.position = p.position[i];
            a.velocity = p.velocity[i];
            a.angular_velocity = p.angular_velocity[i];
        }
        data.atoms.push_back(a);
    }
    return data;
}

/// Appends the atoms of `data` to `p` in order of atom id: particle id = atom id - 1, material =
/// material_of_type[type - 1] (material_of_type[0] is the material of type 1), radius = diameter/2,
/// mass = 4/3 pi r^3 density, inertia = 2/5 m r^2 (body::sphere), velocity and angular velocity
/// from the Velocities section (in 2D: x, y and the z spin; a nonzero z, vz, wx or wy is refused).
template <class Space>
void append_particles(const lammps_data& data, particle_set<Space>& p,
                      const std::vector<std::uint16_t>& material_of_type) {
    std::vector<const lammps_atom*> atoms;
    atoms.reserve(data.atoms.size());
    for (const auto& a : data.atoms) atoms.push_back(&a);
    std::sort(atoms.begin(), atoms.end(), [](const lammps_atom* a, const lammps_atom* b) { return a->id < b->id; });
    // Validate everything first so a refused file leaves `p` unchanged.
    for (const lammps_atom* a : atoms) {
        const std::string atom = "atom " + std::to_string(a->id);
        if (a->id == 0) throw invalid_parameter("atom id", "LAMMPS atom ids start at 1, got 0");
        if (a->type < 1 || static_cast<std::size_t>(a->type) > material_of_type.size()) {
            throw invalid_parameter("material_of_type",
                                    "has no material for LAMMPS type " + std::to_string(a->type) + " of " + atom);
        }
        if constexpr (Space::dim == 2) {
            if (a->position.z() != 0.0 || a->velocity.z() != 0.0 || a->angular_velocity.x() != 0.0 ||
                a->angular_velocity.y() != 0.0) {
                throw invalid_parameter(atom, "has out-of-plane position, velocity or spin in a 2D simulation");
            }
        }
        require_positive(atom + " diameter", a->diameter);
        require_positive(atom + " density", a->density);
    }
    for (std::size_t k = 1; k < atoms.size(); ++k) {
        if (atoms[k]->id == atoms[k - 1]->id)
            throw invalid_parameter("atom id", "duplicate id " + std::to_string(atoms[k]->id));
    }
    p.reserve(p.size() + atoms.size());
    const body_model sphere{};
    for (const lammps_atom* a : atoms) {
        const double radius = 0.5 * a->diameter;
        const double mass = sphere.mass(radius, a->density);
        typename Space::vector x, v;
        if constexpr (Space::dim == 2) {
            x = typename Space::vector(a->position.x(), a->position.y());
            v = typename Space::vector(a->velocity.x(), a->velocity.y());
        } else {
            x = a->position;
            v = a->velocity;
        }
        const std::size_t i = p.add(x, radius, mass, sphere.inertia(mass, radius), material_of_type[a->type - 1], v);
        if constexpr (Space::dim == 2) {
            p.angular_velocity[i] = a->angular_velocity.z();
        } else {
            p.angular_velocity[i] = a->angular_velocity;
        }
        p.id[i] = a->id - 1;
    }
}

}  // namespace talus::io
