#pragma once
// Several OpenMP threads on a shared machine. libgomp's default waits spin for ~300,000
// iterations before sleeping; a spinning thread takes the core that a descheduled team-mate
// needs, and beside other busy processes a 2-thread run went 10-30x slower than 1 thread
// (docs/performance.md, "OpenMP waits"). On an idle machine bounded spinning (GOMP_SPINCOUNT=20000,
// tens of microseconds) is as fast as the default; when other processes want the cores even that
// spins away the team-mate's core, and only passive waits (sleep at once) keep 2 threads near 1
// thread's speed. libgomp reads these variables once, when it loads, before main(): setting them
// later changes nothing. So a program about to run several threads that finds neither variable set
// picks one from the load at its start and restarts itself (same arguments). A choice of the
// caller is kept. The waits change timing only, never results.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include <unistd.h>
#include <cstdlib>

namespace talus_programs {

inline constexpr const char* bounded_spin_count = "20000";

/// Runnable tasks other than this one, from /proc/stat's procs_running: the least of 5 samples
/// 2 ms apart, so that a process that is only starting or ending is not counted. 0 when unknown.
inline unsigned other_runnable_tasks() {
    unsigned long least = std::numeric_limits<unsigned long>::max();
    for (int k = 0; k < 5; ++k) {
        if (k > 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
        std::ifstream in("/proc/stat");
        std::string key;
        unsigned long running = 0;
        bool found = false;
        while (!found && in >> key) {
            if (key == "procs_running") found = static_cast<bool>(in >> running);
            else in.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
        }
        if (!found) return 0;
        least = std::min(least, running);
    }
    return least > 0 ? static_cast<unsigned>(least - 1) : 0;  // the reading thread is running
}

/// The waits for `threads` threads beside `others` runnable tasks on `cores` cores: passive when
/// they would share cores, else bounded spinning.
inline const char* wait_variable(int threads, unsigned others, unsigned cores) {
    return cores == 0 || others + static_cast<unsigned>(threads) > cores ? "OMP_WAIT_POLICY" : "GOMP_SPINCOUNT";
}

inline void prefer_bounded_spinning(int threads, char** argv) {
    if (threads <= 1 || std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
    const char* name = wait_variable(threads, other_runnable_tasks(), std::thread::hardware_concurrency());
    const std::string value = name == std::string("OMP_WAIT_POLICY") ? "passive" : bounded_spin_count;
    if (::setenv(name, value.c_str(), 1) != 0) return;
    ::execv("/proc/self/exe", argv);
    ::unsetenv(name);  // no restart: run on with the default waits
}

/// The OpenMP waits this process runs with, for reports.
inline std::string omp_waits() {
    std::string s;
    for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"})
        if (const char* v = std::getenv(name)) s += (s.empty() ? "" : ",") + std::string(name) + "=" + v;
    return s.empty() ? "default" : s;
}

}  // namespace talus_programs
