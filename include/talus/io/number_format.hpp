#pragma once
// Exact, locale-independent text for numbers in output files.

#include <talus/core/format_number.hpp>

#include <charconv>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>

namespace talus::io {

using talus::format_number;

/// Appends format_number(value) to `out` without a temporary string.
inline void write_number(std::ostream& out, double value) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.write(buffer, result.ptr - buffer);
}

inline void write_number(std::ostream& out, std::int64_t value) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    out.write(buffer, result.ptr - buffer);
}

/// Parses all of `text` as a double (locale-independent, correctly rounded). False on any junk.
inline bool parse_number(std::string_view text, double& value) {
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars refuses '+'
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    return result.ec == std::errc() && result.ptr == text.data() + text.size() && !text.empty();
}

/// Parses all of `text` as an integer. False on junk or overflow.
template <class Integer>
inline bool parse_integer(std::string_view text, Integer& value) {
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    const auto result = std::from_chars(text.data(), text.data() + text.size(), value);
    return result.ec == std::errc() && result.ptr == text.data() + text.size() && !text.empty();
}

}  // namespace talus::io
