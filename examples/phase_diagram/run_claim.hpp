#pragma once
// runs/<run>/run.lock: one process per run across invocations whose grids overlap.
//
// It holds "<pid> <host>" while a process runs that run, so that two invocations (two terminals,
// two queues) never run it twice at once: the second leaves it to the first. A lock whose process
// is gone (same host: killed, crashed) is taken over. The ranks of one MPI job never share a run
// and need no lock. Unlike talus_programs::directory_lock (one program per --out), the file names
// its holder's host and is left for the next invocation to judge.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

namespace phase_diagram {

class run_lock {
public:
    /// The lock of `dir`, or std::nullopt and its holder's "<pid> <host>" in `holder`.
    static std::optional<run_lock> acquire(const std::filesystem::path& dir, std::string& holder) {
        const std::filesystem::path path = dir / "run.lock";
        const std::string me = std::to_string(::getpid()) + " " + host_name();
        for (int attempt = 0; attempt < 2; ++attempt) {
            const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL, 0644);
            if (fd >= 0) {
                const std::string line = me + "\n";
                const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
                ::close(fd);
                if (!written) throw std::runtime_error("cannot write " + path.string());
                return run_lock(path);
            }
            if (errno != EEXIST)
                throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
            std::ifstream in(path);
            long long pid = 0;
            std::string host;
            in >> pid >> host;
            holder = std::to_string(pid) + " " + host;
            const bool gone =
                pid > 0 && host == host_name() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
            if (!gone) return std::nullopt;  // alive, on another host, or being written right now
            std::error_code ec;
            std::filesystem::remove(path, ec);
        }
        return std::nullopt;
    }
    run_lock(run_lock&& other) noexcept : path_(std::exchange(other.path_, {})) {}
    run_lock& operator=(run_lock&&) = delete;
    ~run_lock() {
        std::error_code ec;
        if (!path_.empty()) std::filesystem::remove(path_, ec);
    }

private:
    explicit run_lock(std::filesystem::path path) : path_(std::move(path)) {}
    static std::string host_name() {
        char name[256] = {};
        ::gethostname(name, sizeof name - 1);
        return name[0] ? name : "localhost";
    }
    std::filesystem::path path_;
};

}  // namespace phase_diagram
