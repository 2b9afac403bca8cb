#pragma once
// Portable random numbers for bed preparation: std::mt19937_64 is specified bit for bit by the
// standard, the std::*_distribution classes are not, so the mappings to [0, 1) are our own.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace talus::intruder {

/// A seeded generator with uniform mappings that give the same numbers with every library.
class random_source {
public:
    explicit random_source(std::uint64_t seed) : engine_(seed) {}

    /// Uniform in [0, 1): the top 53 bits of one draw.
    double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    /// Uniform in [lo, hi).
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    /// A point uniform in the disc of the given radius (by rejection, so no trigonometry).
    template <class Vector>
    Vector in_disc(double radius) {
        for (;;) {
            const double x = uniform(-1.0, 1.0), y = uniform(-1.0, 1.0);
            if (x * x + y * y < 1.0) return Vector(radius * x, radius * y);
        }
    }
    std::mt19937_64& engine() noexcept { return engine_; }

private:
    std::mt19937_64 engine_;
};

}  // namespace talus::intruder
