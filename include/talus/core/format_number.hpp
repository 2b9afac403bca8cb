#pragma once
// Exact, locale-independent text for one number (messages, output files).

#include <charconv>
#include <cstdio>
#include <string>

namespace talus {

/// The shortest decimal text that parses back to exactly `value` (std::to_chars): as exact as
/// "%.17g" but without its noise digits (0.3, not 0.29999999999999999), and independent of the
/// C locale. Non-finite values come out as "nan", "inf", "-inf".
inline std::string format_number(double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

/// A computed number for a message: `digits` significant digits, an exponent when needed
/// (printf's %g; the programs keep the C locale).
inline std::string format_significant(double value, int digits) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    return buffer;
}

/// The messages' usual rounding: 6 significant digits (format_number gives every digit, for
/// values the user typed).
inline std::string format_rounded(double value) {
    return format_significant(value, 6);
}

}  // namespace talus
