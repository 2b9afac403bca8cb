#pragma once
// One run per output directory: a program that writes into DIR holds flock(2) on DIR/.run.lock for
// as long as it runs, so a second program started on the same --out is refused at once instead of
// mixing its files with the first's. The kernel drops the lock when the process ends, however it
// ends (a crash or SIGKILL leaves no stale lock to clean up). The file stays; it holds the holder's
// pid for the message.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace talus_programs {

class directory_lock {
public:
    /// The lock of `dir` (which must exist), or std::nullopt when another process holds it; then
    /// `holder` is that process's pid as it wrote it ("" if unreadable). Throws std::runtime_error
    /// when the lock file cannot be opened.
    static std::optional<directory_lock> try_acquire(const std::filesystem::path& dir, std::string& holder) {
        const std::filesystem::path path = dir / ".run.lock";
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) throw std::runtime_error("cannot open " + path.string() + ": " + std::strerror(errno));
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            char text[32] = {};
            const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
            holder = n > 0 ? std::string(text, static_cast<std::size_t>(n)) : std::string();
            while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
            ::close(fd);
            return std::nullopt;
        }
        const std::string pid = std::to_string(::getpid()) + "\n";
        if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
            ::close(fd);
            throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
        }
        return directory_lock(fd);
    }
    directory_lock(directory_lock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
    directory_lock& operator=(directory_lock&&) = delete;
    ~directory_lock() {
        if (fd_ >= 0) ::close(fd_);  // releases the flock
    }

private:
    explicit directory_lock(int fd) : fd_(fd) {}
    int fd_ = -1;
};

/// The one-line refusal when `dir` is locked: names the flag and the holder.
inline std::string locked_message(const std::filesystem::path& dir, const std::string& holder) {
    return "'" + dir.string() + "' is in use by another run" +
           (holder.empty() ? std::string() : " (pid " + holder + ")") +
           ": wait for it to finish or choose another --out";
}

}  // namespace talus_programs
