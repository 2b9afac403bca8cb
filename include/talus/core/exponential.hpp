#pragma once
// exp(-a) for a >= 0 in plain double arithmetic: the same bits on every machine and build (libm's
// exp dispatches on the CPU), and a loop of it vectorises. Error below 2 ulp (tested against
// std::exp in tests/integrate/test_implicit_friction.cpp).

#include <bit>
#include <cstdint>

namespace talus {

/// exp(-a), a >= 0 (a > 745 gives exp(-745), the smallest subnormal, where std::exp gives 0 beyond 745.13).
[[gnu::always_inline]] inline double exp_of_negative(double a) {
    constexpr double log2e = 1.4426950408889634074;
    constexpr double ln2_hi = 6.93147180369123816490e-01;  // Cody-Waite split of ln 2
    constexpr double ln2_lo = 1.90821492927058770002e-10;
    constexpr double round_magic = 6755399441055744.0;  // 1.5 2^52: adding it rounds to an integer
    const double x = a > 745.0 ? -745.0 : -a;
    const double shifted = x * log2e + round_magic;
    const double n = shifted - round_magic;          // nearest integer to x / ln 2
    const double r = (x - n * ln2_hi) - n * ln2_lo;  // |r| <= ln 2 / 2
    // Taylor series of e^r to r^13 (the next term is below 2^-53 relative for |r| <= ln 2 / 2).
    double p = 1.0 / 6227020800.0;
    p = p * r + 1.0 / 479001600.0;
    p = p * r + 1.0 / 39916800.0;
    p = p * r + 1.0 / 3628800.0;
    p = p * r + 1.0 / 362880.0;
    p = p * r + 1.0 / 40320.0;
    p = p * r + 1.0 / 5040.0;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // 2^n in two factors (n >= -1075 here; one factor alone would underflow below -1022).
    const std::int64_t k = std::bit_cast<std::int64_t>(shifted) - std::bit_cast<std::int64_t>(round_magic);
    const std::int64_t half = k / 2;
    const double scale_a = std::bit_cast<double>((half + 1023) << 52);
    const double scale_b = std::bit_cast<double>((k - half + 1023) << 52);
    return (p * scale_a) * scale_b;
}

}  // namespace talus
