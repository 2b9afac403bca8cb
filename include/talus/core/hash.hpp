#pragma once
// The one checksum of talus: FNV-1a, 64 bit (bed-file footers, archives, run keys, state hashes).
// Cheap, and it catches truncation and flipped digits; not a cryptographic hash.

#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace talus {

inline constexpr std::uint64_t fnv1a64_offset_basis = 14695981039346656037ull;

/// FNV-1a of `bytes`, continuing from `hash` (so a sequence of pieces hashes as their concatenation).
inline std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = fnv1a64_offset_basis) noexcept {
    for (unsigned char c : bytes) {
        hash ^= c;
        hash *= 1099511628211ull;
    }
    return hash;
}

/// 16 lower-case hex digits.
inline std::string hex16(std::uint64_t v) {
    char buffer[17];
    std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(v));
    return buffer;
}

}  // namespace talus
