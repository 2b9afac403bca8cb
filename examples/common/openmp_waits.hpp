#pragma once
// Several OpenMP threads on a shared machine. libgomp's default waits spin for ~300,000
// iterations before sleeping; a spinning thread takes the core that a descheduled team-mate
// needs, and beside other busy processes a 2-thread run went up to 10x slower than 1 thread
// (docs/performance.md, "OpenMP waits"). Bounded spinning (GOMP_SPINCOUNT=20000, tens of
// microseconds) measured as fast as the default on an idle machine. libgomp reads these variables
// once, when it loads, before main(): setting them later changes nothing. So a program about to
// run several threads that finds neither variable set sets the bound and restarts itself (same
// arguments). A choice of the caller is kept (OMP_WAIT_POLICY=passive is best on a loaded machine).
#include <cstdlib>
#include <string>

#include <unistd.h>

namespace talus_programs {

inline constexpr const char* bounded_spin_count = "20000";

inline void prefer_bounded_spinning(int threads, char** argv) {
    if (threads <= 1 || std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
    if (::setenv("GOMP_SPINCOUNT", bounded_spin_count, 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    ::unsetenv("GOMP_SPINCOUNT");  // no restart: run on with the default waits
}

/// The OpenMP waits this process runs with, for reports.
inline std::string omp_waits() {
    std::string s;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* v = std::getenv(name)) s += (s.empty() ? "" : ",") + std::string(name) + "=" + v;
    return s.empty() ? "default" : s;
}

}  // namespace talus_programs
