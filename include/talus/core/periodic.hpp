#pragma once
// Which axes are periodic, and over what interval: shared by boundaries and neighbour search.

#include <array>
#include <cmath>

namespace talus {

struct periodic_axes {
    std::array<bool, 3> periodic{false, false, false};
    std::array<double, 3> lower{0.0, 0.0, 0.0};
    std::array<double, 3> length{0.0, 0.0, 0.0};

    bool any() const noexcept { return periodic[0] || periodic[1] || periodic[2]; }

    /// Minimum-image correction of a separation vector, in place.
    template <class Vector>
    void minimum_image(Vector& d) const {
        for (int a = 0; a < static_cast<int>(d.size()); ++a) {
            if (periodic[a]) d[a] -= length[a] * std::nearbyint(d[a] / length[a]);
        }
    }
    /// Coordinate x of axis a mapped into [lower, lower + length) (for a periodic axis a).
    double wrapped(int a, double x) const noexcept { return x - length[a] * std::floor((x - lower[a]) / length[a]); }
    /// Maps a position into [lower, lower + length) on periodic axes, in place.
    template <class Vector>
    void wrap(Vector& x) const {
        for (int a = 0; a < static_cast<int>(x.size()); ++a) {
            if (periodic[a]) x[a] = wrapped(a, x[a]);
        }
    }
};

}  // namespace talus
