#pragma once
// The figure step: rise.png and snapshots.png, drawn by the plotting script (tools/plot_intruder.py,
// installed in share/talus) with Python after the run. The program says the command it runs;
// --no-plots skips the step.

#include "program.hpp"

#include "../common/interrupt.hpp"  // signal names
#include "../common/progress.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>

// The plotting scripts' folder relative to the program's own (build tree: bin/ and share/talus/
// side by side, as installed).
#ifndef INTRUDER_SCRIPT_DIR
#define INTRUDER_SCRIPT_DIR "../share/talus"
#endif

namespace intruder_app {

/// The plotting script: $INTRUDER_PLOT_SCRIPT, else plot_intruder.py in INTRUDER_SCRIPT_DIR
/// relative to this program's folder (so an installed or moved program finds its own).
inline fs::path plot_script() {
    const char* env = std::getenv("INTRUDER_PLOT_SCRIPT");
    if (env && *env) return fs::path(env);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return (exe.parent_path() / INTRUDER_SCRIPT_DIR / "plot_intruder.py").lexically_normal();
}

/// The script's Python: $INTRUDER_PYTHON, else Debian's (which has matplotlib).
inline std::string plot_python() {
    const char* env = std::getenv("INTRUDER_PYTHON");
    return env && *env ? env : "/usr/bin/python3";
}

/// A wait status from std::system in words.
inline std::string wait_status_text(int status, const std::string& python) {
    if (status == -1) return "could not start a shell";
    if (WIFEXITED(status)) {
        const int code = WEXITSTATUS(status);
        return "exit status " + std::to_string(code) + (code == 127 ? ": " + python + " not found" : std::string());
    }
    if (WIFSIGNALED(status)) return "killed by " + talus_programs::interrupted::signal_name(WTERMSIG(status));
    return "wait status " + std::to_string(status);
}

/// `text` quoted for the shell.
inline std::string shell_quoted(const std::string& text) {
    std::string q = "'";
    for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

/// Draws the pictures of the run in `out`; false (with a warning) when that fails. Says the
/// command first, unless `quiet` (which also silences the script).
inline bool draw_figures(const fs::path& out, bool quiet, talus_programs::progress_line& progress) {
    const fs::path script = plot_script();
    const std::string python = plot_python();
    std::error_code ec;
    if (!fs::is_regular_file(script, ec)) {
        std::cerr << said("warning: plotting script ") << script << " not found; no pictures\n";
        return false;
    }
    if (python.find('/') != std::string::npos && ::access(python.c_str(), X_OK) != 0) {
        std::cerr << said("warning: the plotting script's python ") << python
                  << " is not an executable file; no pictures\n";
        return false;
    }
    const std::string command =
        shell_quoted(python) + " " + shell_quoted(script.string()) + " " + shell_quoted(out.string());
    progress.note(said("pictures: ") + command + " (--no-plots skips them)");
    const int status = std::system((command + (quiet ? " > /dev/null" : "")).c_str());
    if (status != 0) {
        std::cerr << said("warning: the plotting script failed (") << wait_status_text(status, python)
                  << "); no pictures\n";
        return false;
    }
    return true;
}

}  // namespace intruder_app
