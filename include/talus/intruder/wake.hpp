#pragma once
// The wake of the moving intruder, for the paper's claim (iii) (sinking comes with a large cavity
// in the wake within the first period) and the cavity model's picture: how much empty space the
// intruder leaves behind it, and how fast the discs under it move. Definitions: docs/intruder.md.

#include <talus/core/error.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/space.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <vector>

namespace talus::intruder {

/// The wake at one instant.
struct wake_measure {
    double region_area = 0.0;    ///< area of the wake region (the intruder excluded) [m^2]
    double void_area = 0.0;      ///< part of it covered by no disc [m^2]
    double void_fraction = 0.0;  ///< void_area / region_area
    double base_speed = 0.0;     ///< rms speed of the discs under the intruder (the cavity base) [m/s]
    std::size_t base_discs = 0;  ///< how many discs that is
};

/// Where to look.
struct wake_spec {
    double length = 0.06;      ///< extent of the region behind the intruder's edge [m]
    double resolution = 1e-3;  ///< grid spacing of the area count [m]
    double base_depth = 0.02;  ///< the base: disc centres up to this far below the intruder's bottom [m]
    double left = -std::numeric_limits<double>::infinity();  ///< the region ends at the walls [m]
    double right = std::numeric_limits<double>::infinity();
};

/// The wake region is the band of the intruder's height (|y - y_I| <= R) from its centre to
/// `length` beyond its trailing edge, on the side opposite to `direction` (the sign of v_x; 0 is
/// taken as +), minus the intruder itself. Its empty area is counted on a grid of cell centres
/// (error ~ perimeter x resolution). The base: the discs with centres within `base_depth` below
/// the intruder's bottom and |x - x_I| <= R + length. The region is cut at the walls (`left`,
/// `right`), so that the space beyond them does not count as void.
inline wake_measure measure_wake(const particle_set<space2>& p, std::size_t intruder, double direction,
                                 const wake_spec& spec = {}) {
    require_positive("wake length", spec.length);
    require_positive("wake resolution", spec.resolution);
    require_positive("wake base depth", spec.base_depth);
    if (intruder >= p.size()) throw invalid_parameter("intruder", "index out of range");
    const double xi = p.position[intruder].x(), yi = p.position[intruder].y(), R = p.radius[intruder];
    const double behind = direction < 0.0 ? 1.0 : -1.0;  // moving left: the wake is on the right
    const double x_lo = std::max(spec.left, behind > 0 ? xi : xi - R - spec.length);
    const double x_hi = std::min(spec.right, behind > 0 ? xi + R + spec.length : xi);
    if (!(x_hi > x_lo)) throw invalid_parameter("wake region", "lies outside the walls");
    const double y_lo = yi - R, y_hi = yi + R;
    const double h = spec.resolution;
    // Bounded in double: a cell count beyond size_t would make the casts undefined.
    const double nx_real = std::ceil((x_hi - x_lo) / h), ny_real = std::ceil((y_hi - y_lo) / h);
    if (!(nx_real * ny_real <= 5e7))
        throw invalid_parameter("wake resolution", "too fine for the region (over 5e7 cells)");
    const auto nx = static_cast<std::size_t>(nx_real);
    const auto ny = static_cast<std::size_t>(ny_real);
    // covered: 0 outside the region (inside the intruder), 1 empty, 2 covered by a disc.
    std::vector<unsigned char> cell(nx * ny, 1);
    const auto cx = [&](std::size_t a) { return x_lo + (static_cast<double>(a) + 0.5) * h; };
    const auto cy = [&](std::size_t b) { return y_lo + (static_cast<double>(b) + 0.5) * h; };
    for (std::size_t b = 0; b < ny; ++b)
        for (std::size_t a = 0; a < nx; ++a) {
            const double dx = cx(a) - xi, dy = cy(b) - yi;
            if (cx(a) > x_hi || cy(b) > y_hi || dx * dx + dy * dy <= R * R) cell[b * nx + a] = 0;
        }
    wake_measure m;
    double base_speed2 = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (i == intruder) continue;
        const double x = p.position[i].x(), y = p.position[i].y(), r = p.radius[i];
        if (y + r < yi - R - spec.base_depth) continue;  // below both regions
        if (y <= yi - R && y >= yi - R - spec.base_depth && std::abs(x - xi) <= R + spec.length) {
            base_speed2 += p.velocity[i].squaredNorm();
            ++m.base_discs;
        }
        if (x + r < x_lo || x - r > x_hi || y + r < y_lo || y - r > y_hi) continue;
        const auto first = [&](double lo, double origin) {
            return static_cast<std::size_t>(std::max(0.0, std::floor((lo - origin) / h)));
        };
        const std::size_t a0 = first(x - r, x_lo), a1 = std::min(nx, first(x + r, x_lo) + 1);
        const std::size_t b0 = first(y - r, y_lo), b1 = std::min(ny, first(y + r, y_lo) + 1);
        for (std::size_t b = b0; b < b1; ++b)
            for (std::size_t a = a0; a < a1; ++a) {
                unsigned char& c = cell[b * nx + a];
                if (c != 1) continue;
                const double dx = cx(a) - x, dy = cy(b) - y;
                if (dx * dx + dy * dy <= r * r) c = 2;
            }
    }
    std::size_t inside = 0, empty = 0;
    for (const unsigned char c : cell) {
        inside += c != 0;
        empty += c == 1;
    }
    m.region_area = static_cast<double>(inside) * h * h;
    m.void_area = static_cast<double>(empty) * h * h;
    m.void_fraction = inside ? m.void_area / m.region_area : 0.0;
    m.base_speed = m.base_discs ? std::sqrt(base_speed2 / static_cast<double>(m.base_discs)) : 0.0;
    return m;
}

}  // namespace talus::intruder
