#pragma once
// The program's name (intruder, drag) and its two kinds of refusal: every header of the program
// says things through these.

#include <talus/intruder.hpp>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace intruder_app {

namespace fs = std::filesystem;
namespace intruder = talus::intruder;

/// The program's name, the prefix of its messages ("intruder", "drag"); set by run().
inline std::string& program_name() {
    static std::string name = "intruder";
    return name;
}
inline std::string said(const std::string& text) {
    return program_name() + ": " + text;
}

/// Bad input: one line naming the flag, exit code 2.
struct usage_error : std::runtime_error {
    usage_error(const std::string& flag, const std::string& problem)
        : std::runtime_error(flag.empty() ? problem : flag + ": " + problem) {}
};

}  // namespace intruder_app
