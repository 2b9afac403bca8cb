#pragma once
// Files read whole or by their first line, and the fingerprint that tells two texts apart.
#include <talus/core/hash.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace phase_diagram {

/// FNV-1a of a text, as 16 hex digits.
inline std::string fingerprint(const std::string& text) {
    return talus::hex16(talus::fnv1a64(text));
}

inline std::string file_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream o;
    o << in.rdbuf();
    return o.str();
}

/// The first line of a file ("" when it cannot be read): a bed file's title.
inline std::string first_line(const std::filesystem::path& path) {
    std::string first;
    std::ifstream in(path);
    std::getline(in, first);
    return first;
}

}  // namespace phase_diagram
