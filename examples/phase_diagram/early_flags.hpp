#pragma once
// The one flag read before MPI starts and the full parse runs: --threads-per-run, for the OpenMP waits.
#include <cstdlib>
#include <string>

namespace phase_diagram {

/// --threads-per-run as given (parse() checks it): 1 when absent or malformed.
inline int requested_threads_per_run(int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const std::string flag = "--threads-per-run";
        std::string value;
        if (a == flag && i + 1 < argc) value = argv[i + 1];
        else if (a.rfind(flag + "=", 0) == 0) value = a.substr(flag.size() + 1);
        else continue;
        char* end = nullptr;
        const long n = std::strtol(value.c_str(), &end, 10);
        return end != value.c_str() && *end == '\0' && n > 1 && n <= 1024 ? static_cast<int>(n) : 1;
    }
    return 1;
}

}  // namespace phase_diagram
