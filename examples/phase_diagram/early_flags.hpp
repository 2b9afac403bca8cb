#pragma once
// The one flag read before MPI starts and the full parse runs: --threads-per-run, for the OpenMP waits.
#include "../common/command_line.hpp"

#include <cstdlib>
#include <string>

namespace phase_diagram {

/// --threads-per-run as given (parse() checks it): 1 when absent or malformed.
inline int requested_threads_per_run(int argc, char** argv) {
    const std::string value = talus_programs::flag_value(argc, argv, "--threads-per-run").value_or("");
    char* end = nullptr;
    const long n = std::strtol(value.c_str(), &end, 10);
    return end != value.c_str() && *end == '\0' && n > 1 && n <= 1024 ? static_cast<int>(n) : 1;
}

}  // namespace phase_diagram
