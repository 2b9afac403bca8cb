#pragma once
// Exact, locale-independent text for one number (messages, output files).

#include <charconv>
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

}  // namespace talus
