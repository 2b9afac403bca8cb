#pragma once
// SIGINT, SIGTERM and SIGHUP end a long run cleanly: the handler only records the signal; the
// run loop looks at it between chunks of steps, writes a checkpoint there and throws `interrupted`,
// and the program says how to resume and exits with the shell's code for that signal (128 + n).
// The handler resets itself (SA_RESETHAND): a second signal kills the process at once.
#include <csignal>
#include <stdexcept>
#include <string>

#include <string.h>

namespace talus_programs {

inline volatile std::sig_atomic_t& pending_signal() {
    static volatile std::sig_atomic_t signal_number = 0;
    return signal_number;
}

extern "C" inline void talus_record_signal(int number) {
    pending_signal() = number;
}

/// Installs the handler for SIGINT, SIGTERM and SIGHUP.
inline void catch_interrupts() {
    struct sigaction action {};
    action.sa_handler = talus_record_signal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESETHAND;
    for (int number : {SIGINT, SIGTERM, SIGHUP}) sigaction(number, &action, nullptr);
}

/// Thrown by a run loop that stopped for a signal; `checkpoint` is empty when nothing was saved.
struct interrupted : std::runtime_error {
    interrupted(int number, std::string saved_to, std::string where)
        : std::runtime_error("interrupted by " + signal_name(number) + " " + where),
          signal(number),
          checkpoint(std::move(saved_to)) {}
    static std::string signal_name(int number) {
        const char* abbreviation = sigabbrev_np(number);
        return abbreviation ? std::string("SIG") + abbreviation : "signal " + std::to_string(number);
    }
    /// The conventional exit status of a process ended by the signal.
    int exit_code() const { return 128 + signal; }
    int signal;
    std::string checkpoint;
};

/// Throws `interrupted` (nothing saved) when a signal is pending: for stages with nothing to keep.
inline void throw_if_interrupted(const std::string& where) {
    if (const int number = pending_signal()) throw interrupted(number, "", where);
}

}  // namespace talus_programs
