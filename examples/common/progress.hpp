#pragma once
// Progress reports of the long-running programs (intruder, phase_diagram, wake): the step rate
// and ETA, the clock format, and a status line that rewrites itself on a terminal.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

#include <unistd.h>

namespace talus_programs {

/// "42s", "3m07s", "2h05m"; "?" for a negative or non-finite time.
inline std::string clock_text(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "?";
    const auto s = static_cast<long long>(std::llround(seconds));
    char b[32];
    if (s >= 3600) std::snprintf(b, sizeof b, "%lldh%02lldm", s / 3600, (s / 60) % 60);
    else if (s >= 60) std::snprintf(b, sizeof b, "%lldm%02llds", s / 60, s % 60);
    else std::snprintf(b, sizeof b, "%llds", s);
    return b;
}

/// A bed preparation's status line: no ETA exists (a stage ends when the bed is quiet), so it
/// shows how far the kinetic energy per particle is from the stage's target.
inline std::string settle_text(std::string_view program, std::string_view stage, double simulated_time,
                               double energy_per_particle, double target, double wall_seconds) {
    char line[200], ends[32] = "timed";  // a timed stage (target 0) ends at its time, whatever its energy
    if (target > 0.0) std::snprintf(ends, sizeof ends, "target %.0e", target);
    std::snprintf(line, sizeof line, "%.*s: bed  %-10.*s  t = %.3f s  E/particle = %.2e J (%s)  %s",
                  static_cast<int>(program.size()), program.data(), static_cast<int>(stage.size()), stage.data(),
                  simulated_time, energy_per_particle, ends, clock_text(wall_seconds).c_str());
    return line;
}

/// Steps per wall second since the first update (a run resumed from a checkpoint counts only the
/// steps it made itself) and the time left at that rate.
class step_rate {
public:
    void update(std::uint64_t step) {
        now_ = std::chrono::steady_clock::now();
        if (!started_) started_ = true, start_ = now_, first_step_ = step;
        step_ = step;
    }
    double per_second() const {
        const double wall = std::chrono::duration<double>(now_ - start_).count();
        return wall > 0 ? static_cast<double>(step_ - first_step_) / wall : 0.0;
    }
    /// Seconds to reach `steps`; NaN while no rate is known.
    double eta_seconds(std::uint64_t steps) const {
        const double rate = per_second();
        return rate > 0 ? static_cast<double>(steps - std::min(step_, steps)) / rate : NAN;
    }

private:
    bool started_ = false;
    std::chrono::steady_clock::time_point start_{}, now_{};
    std::uint64_t first_step_ = 0, step_ = 0;
};

/// One status line on stderr: rewritten in place on a terminal (at most every 0.5 s), a new line
/// every 10 s otherwise (logs of long runs stay short).
class progress_line {
public:
    explicit progress_line(bool enabled) : enabled_(enabled), tty_(::isatty(2) != 0) {}
    void show(const std::string& text, bool force = false) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        const double since = std::chrono::duration<double>(now - last_).count();
        if (!force && since < (tty_ ? 0.5 : 10.0)) return;
        last_ = now;
        // On a terminal, blank only what the previous line had beyond this one.
        if (tty_)
            std::fprintf(stderr, "\r%s%*s", text.c_str(),
                         static_cast<int>(shown_ > text.size() ? shown_ - text.size() : 0), "");
        else std::fprintf(stderr, "%s\n", text.c_str());
        shown_ = text.size();
        std::fflush(stderr);
        open_ = tty_;
    }
    void done() {
        if (enabled_ && open_) std::fprintf(stderr, "\n");
        open_ = false;
        shown_ = 0;
    }
    void note(const std::string& text) {
        if (!enabled_) return;
        done();
        std::fprintf(stderr, "%s\n", text.c_str());
    }

private:
    bool enabled_, tty_;
    bool open_ = false;
    std::size_t shown_ = 0;  ///< length of the line on the terminal
    std::chrono::steady_clock::time_point last_{};
};

}  // namespace talus_programs
