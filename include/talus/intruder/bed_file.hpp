#pragma once
// Beds as LAMMPS data files (atom_style sphere): type 1 = bed disc, type 2 = intruder, the side
// walls at xlo/xhi, the floor at ylo, full precision, with velocities. Reading back gives the
// same particles bit for bit (talus::io guarantees exact numbers and masses).

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/intruder/bed.hpp>
#include <talus/intruder/system.hpp>
#include <talus/io/lammps_data.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace talus::intruder {

/// Disc overlaps beyond this fraction of the smaller radius are refused at load: the bound of the
/// runs' health check (simulation::set_health_check), which would stop the run at its first check.
/// Settled beds are far below it but not tiny: Hertz overlaps grow with depth and softness, and at
/// E = 5 MPa the committed beds reach 5 % (8 d deep) and 17 % (37 d deep) of the smaller radius;
/// at E = 70 GPa, 0.01 %.
inline constexpr double max_bed_overlap = 0.5;

/// Overlaps between the discs of `p`, each relative to the smaller radius of its pair.
struct overlap_summary {
    double worst = 0.0;                 ///< largest (0 when no two discs touch)
    std::size_t first = 0, second = 0;  ///< indices of the worst pair
    std::size_t above = 0;              ///< pairs whose overlap exceeds the threshold
};

/// Every overlapping pair in O(N): each disc is entered into the cells of a grid (side two median
/// radii) that its bounding square covers; a pair is examined in one cell, the lowest of the two
/// squares' intersection. Discs much larger than the median are compared with all the others.
inline overlap_summary disc_overlaps(const particle_set<space2>& p, double threshold) {
    overlap_summary s;
    const std::size_t n = p.size();
    if (n < 2) return s;
    const auto examine = [&](std::size_t i, std::size_t j) {
        const double reach = p.radius[i] + p.radius[j];
        const double d2 = (p.position[i] - p.position[j]).squaredNorm();
        if (!(d2 < reach * reach)) return;
        const double relative = (reach - std::sqrt(d2)) / std::min(p.radius[i], p.radius[j]);
        if (relative > threshold) ++s.above;
        if (relative > s.worst) s = {relative, std::min(i, j), std::max(i, j), s.above};
    };
    std::vector<double> radii(p.radius.begin(), p.radius.end());
    std::nth_element(radii.begin(), radii.begin() + static_cast<std::ptrdiff_t>(n / 2), radii.end());
    double h = 2.0 * radii[n / 2];
    double lo_x = p.position[0].x(), lo_y = p.position[0].y(), span = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        lo_x = std::min(lo_x, p.position[i].x() - p.radius[i]);
        lo_y = std::min(lo_y, p.position[i].y() - p.radius[i]);
    }
    for (std::size_t i = 0; i < n; ++i)
        span = std::max({span, p.position[i].x() + p.radius[i] - lo_x, p.position[i].y() + p.radius[i] - lo_y});
    h = std::max(h, span / 1e9);  // cell indices fit 32 bits
    std::vector<std::size_t> large;
    std::vector<std::array<std::uint32_t, 2>> low(n);
    std::vector<std::pair<std::uint64_t, std::size_t>> entries;  // (cell, disc)
    entries.reserve(4 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const double r = p.radius[i];
        if (r > 8.0 * h) {  // would cover more than 16 x 16 cells
            large.push_back(i);
            continue;
        }
        const auto cell = [&](double v, double lo) { return static_cast<std::uint32_t>(std::floor((v - lo) / h)); };
        const std::uint32_t x0 = cell(p.position[i].x() - r, lo_x), x1 = cell(p.position[i].x() + r, lo_x);
        const std::uint32_t y0 = cell(p.position[i].y() - r, lo_y), y1 = cell(p.position[i].y() + r, lo_y);
        low[i] = {x0, y0};
        for (std::uint32_t cx = x0; cx <= x1; ++cx)
            for (std::uint32_t cy = y0; cy <= y1; ++cy) entries.emplace_back((std::uint64_t{cx} << 32) | cy, i);
    }
    std::sort(entries.begin(), entries.end());
    for (std::size_t a = 0; a < entries.size();) {
        std::size_t b = a;
        while (b < entries.size() && entries[b].first == entries[a].first) ++b;
        const auto cx = static_cast<std::uint32_t>(entries[a].first >> 32),
                   cy = static_cast<std::uint32_t>(entries[a].first);
        for (std::size_t u = a; u < b; ++u)
            for (std::size_t v = u + 1; v < b; ++v) {
                const std::size_t i = entries[u].second, j = entries[v].second;
                if (std::max(low[i][0], low[j][0]) == cx && std::max(low[i][1], low[j][1]) == cy) examine(i, j);
            }
        a = b;
    }
    std::vector<char> is_large(n, 0);
    for (std::size_t i : large) is_large[i] = 1;
    for (std::size_t i : large)
        for (std::size_t j = 0; j < n; ++j)
            if (j != i && (!is_large[j] || j > i)) examine(i, j);
    return s;
}

/// Writes `b` to `path` (atomically). `title` goes on the file's first line.
inline void save_bed(const std::filesystem::path& path, const bed& b, const std::string& title) {
    if (!b.has_intruder()) throw invalid_parameter("bed", "has no intruder");
    const auto& p = b.particles;
    double top = 0.0, largest = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        top = std::max(top, p.position[i].y() + p.radius[i]);
        largest = std::max(largest, p.radius[i]);
    }
    // Room above the bed for the intruder to rise out of it; z: a slab one small-disc thick.
    const std::array<double, 3> lower{0.0, 0.0, -0.5 * largest}, upper{b.width, top + 4.0 * largest, 0.5 * largest};
    std::vector<int> type_of_material(3, io::lammps_type_bed);
    type_of_material[intruder_material] = io::lammps_type_intruder;
    auto data = io::to_lammps_data(p, lower, upper, type_of_material);
    data.title = title;
    io::write_lammps_data(path, data);
}

/// Reads a bed: exactly one type-2 atom (the intruder), the others bed discs (type 1). The box's
/// xlo/xhi are the walls and ylo the floor; the container is moved to [0, xhi - xlo] x [0, inf).
/// Masses and inertias follow LAMMPS's and talus's sphere convention (m = 4/3 pi r^3 rho, I = 2/5 m r^2).
/// Refused (talus::invalid_parameter naming the file, and the line when one line is at fault): what
/// read_lammps_data refuses, other than 2 types or 1 intruder, out-of-plane values, a disc beyond a
/// wall or the floor by more than half its radius, two discs overlapping by more than
/// max_bed_overlap of the smaller radius.
inline bed load_bed(const std::filesystem::path& path) {
    const auto data = io::read_lammps_data(path);
    const std::string where = path.string();
    if (data.atom_types > 2)
        throw invalid_parameter(
            where, "has " + std::to_string(data.atom_types) + " atom types; a bed has 2 (1 = disc, 2 = intruder)");
    const auto at = [&](std::uint32_t id) {  // "<file>:<line>" of atom `id`
        for (const auto& a : data.atoms)
            if (a.id == id && a.line > 0) return where + ":" + std::to_string(a.line);
        return where;
    };
    for (const auto& a : data.atoms)
        if (a.position.z() != 0.0 || a.velocity.z() != 0.0 || a.angular_velocity.x() != 0.0 ||
            a.angular_velocity.y() != 0.0)
            throw invalid_parameter(
                at(a.id), "atom " + std::to_string(a.id) + " has a z, vz, wx or wy that is not 0 (a bed is 2D)");
    bed b;
    b.width = data.upper[0] - data.lower[0];
    try {
        io::append_particles(data, b.particles, {bed_material, intruder_material});
    } catch (const invalid_parameter& e) {
        throw invalid_parameter(where, e.what());
    }
    std::size_t intruders = 0;
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        if (b.particles.material[i] == intruder_material) b.intruder = i, ++intruders;
        if (data.lower[0] != 0.0 || data.lower[1] != 0.0)
            b.particles.position[i] -= Eigen::Vector2d(data.lower[0], data.lower[1]);
    }
    if (intruders != 1)
        throw invalid_parameter(
            where, "has " + std::to_string(intruders) + " intruders (type 2 atoms); a bed has exactly one");
    if (b.particles.size() < 2) throw invalid_parameter(where, "has no bed discs");
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        const auto& x = b.particles.position[i];
        const double r = b.particles.radius[i];
        if (x.x() - r < -0.5 * r || x.x() + r > b.width + 0.5 * r || x.y() - r < -0.5 * r)
            throw invalid_parameter(at(b.particles.id[i] + 1),
                                    "atom " + std::to_string(b.particles.id[i] + 1) +
                                        " overlaps a wall or the floor by more than half its radius");
    }
    const overlap_summary o = disc_overlaps(b.particles, max_bed_overlap);
    if (o.above > 0) {
        const std::uint32_t i = b.particles.id[o.first] + 1, j = b.particles.id[o.second] + 1;
        const std::string amount = format_significant(100.0 * o.worst, 3) + " %";
        const bool same = b.particles.position[o.first] == b.particles.position[o.second];
        throw invalid_parameter(
            where, "atoms " + std::to_string(i) + " and " + std::to_string(j) +
                       (same ? " have the same centre" : " overlap by " + amount + " of the smaller radius") +
                       ": not a settled bed (" + std::to_string(o.above) +
                       (o.above == 1 ? " pair overlaps" : " pairs overlap") + " by more than the " +
                       std::to_string(static_cast<int>(100.0 * max_bed_overlap)) + " % a run allows)");
    }
    return b;
}

}  // namespace talus::intruder
