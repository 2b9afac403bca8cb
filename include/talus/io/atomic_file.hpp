#pragma once
// Crash-safe output: every file talus writes appears complete or not at all.
//
// The bytes go to a temporary file in the target's directory (same file system, so the final
// rename is atomic), which is flushed to disk (fsync) and then renamed over the target; the
// directory is fsynced too so the rename itself survives a power cut. Until the rename the target
// keeps its old contents; a failed or abandoned write removes the temporary file.

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace talus::io {

namespace detail {

/// "<path>: <reason>[: <strerror(errno)>]" as std::runtime_error.
inline std::runtime_error io_error(const std::filesystem::path& path, const std::string& reason, int error_number = 0) {
    std::string message = path.string() + ": " + reason;
    if (error_number != 0) message += ": " + std::string(std::strerror(error_number));
    return std::runtime_error(message);
}

/// Writes through a POSIX file descriptor (std::filebuf cannot fsync). Remembers the first errno.
class fd_streambuf : public std::streambuf {
public:
    explicit fd_streambuf(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }
    fd_streambuf(const fd_streambuf&) = delete;
    fd_streambuf& operator=(const fd_streambuf&) = delete;

    int error() const noexcept { return error_; }

protected:
    int_type overflow(int_type ch) override {
        if (!flush_buffer()) return traits_type::eof();
        if (!traits_type::eq_int_type(ch, traits_type::eof())) {
            *pptr() = traits_type::to_char_type(ch);
            pbump(1);
        }
        return traits_type::not_eof(ch);
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        if (n >= static_cast<std::streamsize>(sizeof buffer_)) {  // large blocks bypass the buffer
            if (!flush_buffer() || !write_all(s, static_cast<std::size_t>(n))) return 0;
            return n;
        }
        return std::streambuf::xsputn(s, n);
    }
    int sync() override { return flush_buffer() ? 0 : -1; }

private:
    bool flush_buffer() {
        const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
        const bool ok = write_all(pbase(), n);
        setp(buffer_, buffer_ + sizeof buffer_);
        return ok;
    }
    bool write_all(const char* data, std::size_t n) {
        if (error_ != 0) return false;
        while (n > 0) {
            const ssize_t written = ::write(fd_, data, n);
            if (written < 0) {
                if (errno == EINTR) continue;
                error_ = errno;
                return false;
            }
            data += written;
            n -= static_cast<std::size_t>(written);
        }
        return true;
    }

    int fd_;
    int error_ = 0;
    char buffer_[1 << 16];
};

/// A fresh, unique name next to `target`: ".<name>.tmp-<pid>-<counter>".
inline std::filesystem::path temporary_sibling(const std::filesystem::path& target, unsigned attempt) {
    static std::atomic<unsigned long> counter{0};
    const auto n = counter.fetch_add(1, std::memory_order_relaxed);
    std::string name = ".";  // built by appends: "const char* + string&&" trips a GCC 12 -Wrestrict false positive
    name += target.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(n);
    if (attempt) {
        name += '-';
        name += std::to_string(attempt);
    }
    return target.parent_path() / name;
}

/// Flushes a directory entry change (the rename) to disk. Failure here is not fatal: some file
/// systems refuse fsync on directories, and the data itself is already safe.
inline void sync_directory(const std::filesystem::path& directory) {
    const std::string dir = directory.empty() ? std::string(".") : directory.string();
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)::fsync(fd);
        ::close(fd);
    }
}

}  // namespace detail

/// An output stream to `path` that replaces the file only on `commit()`.
/// Destroying it uncommitted (or calling `discard()`) removes the temporary file and leaves the
/// target as it was. Use it to stream large or long-running outputs (dumps, time series).
///
/// Long runs that checkpoint use the resumable form: the bytes go to the fixed name
/// "<path>.partial", `durable_size()` (flush + fsync) gives the length to store in a checkpoint,
/// and after a crash `resume(path, size)` reopens the partial file cut back to that length, so the
/// resumed run's output is byte-identical to an uninterrupted one. A resumable file that is
/// abandoned (destroyed uncommitted) keeps its partial file for that purpose.
class atomic_output_file {
public:
    explicit atomic_output_file(std::filesystem::path path) : path_(std::move(path)) {
        check_target();
        for (unsigned attempt = 0; attempt < 100; ++attempt) {
            temporary_ = detail::temporary_sibling(path_, attempt);
            fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
            if (fd_ >= 0 || errno != EEXIST) break;
        }
        if (fd_ < 0) fail_open(errno);
        attach();
    }

    /// A resumable output: writes "<path>.partial" (replacing any old one), renamed at commit().
    static atomic_output_file resumable(std::filesystem::path path) {
        atomic_output_file f(std::move(path), resumable_tag{});
        f.fd_ = ::open(f.temporary_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
        if (f.fd_ < 0) f.fail_open(errno);
        f.attach();
        return f;
    }

    /// Reopens the resumable output of an interrupted run, cut back to `size` bytes (a value from
    /// durable_size()). Throws std::runtime_error when the partial file is missing or shorter.
    static atomic_output_file resume(std::filesystem::path path, std::uint64_t size) {
        atomic_output_file f(std::move(path), resumable_tag{});
        f.fd_ = ::open(f.temporary_.c_str(), O_WRONLY | O_CLOEXEC);
        if (f.fd_ < 0) {
            const int e = errno;
            f.temporary_.clear();  // not ours to remove
            throw detail::io_error(f.path_, "cannot resume: cannot open '" + f.partial_path().string() + "'", e);
        }
        struct stat info {};
        if (::fstat(f.fd_, &info) != 0 || static_cast<std::uint64_t>(info.st_size) < size) {
            ::close(std::exchange(f.fd_, -1));
            f.temporary_.clear();
            throw detail::io_error(f.path_, "cannot resume: '" + f.partial_path().string() + "' is shorter (" +
                                                std::to_string(info.st_size) + " bytes) than the checkpoint says (" +
                                                std::to_string(size) + ")");
        }
        if (::ftruncate(f.fd_, static_cast<off_t>(size)) != 0 || ::lseek(f.fd_, 0, SEEK_END) < 0)
            f.fail("cannot resume", errno);
        f.attach();
        return f;
    }

    atomic_output_file(atomic_output_file&& other) noexcept
        : path_(std::move(other.path_)),
          temporary_(std::exchange(other.temporary_, {})),
          fd_(std::exchange(other.fd_, -1)),
          resumable_(other.resumable_),
          buffer_(std::move(other.buffer_)),
          stream_(std::move(other.stream_)) {}
    /// Finishes with the current output as the destructor would, then takes over `other`'s.
    atomic_output_file& operator=(atomic_output_file&& other) noexcept {
        if (this != &other) {
            release();
            path_ = std::move(other.path_);
            temporary_ = std::exchange(other.temporary_, {});
            fd_ = std::exchange(other.fd_, -1);
            resumable_ = other.resumable_;
            buffer_ = std::move(other.buffer_);
            stream_ = std::move(other.stream_);
        }
        return *this;
    }
    atomic_output_file(const atomic_output_file&) = delete;
    atomic_output_file& operator=(const atomic_output_file&) = delete;
    ~atomic_output_file() { release(); }

    const std::filesystem::path& path() const noexcept { return path_; }
    /// Where the bytes are until commit() (for diagnostics).
    const std::filesystem::path& temporary_path() const noexcept { return temporary_; }
    /// The fixed temporary name of a resumable output.
    std::filesystem::path partial_path() const { return std::filesystem::path(path_.string() + ".partial"); }
    bool is_open() const noexcept { return fd_ >= 0; }

    std::ostream& stream() {
        if (!is_open()) throw detail::io_error(path_, "output file already committed or discarded");
        return *stream_;
    }

    /// Pushes buffered bytes to the temporary file (not to disk). Throws on a write error.
    void flush() {
        stream().flush();
        check_stream("write failed");
    }

    /// Flushes and fsyncs; returns the number of bytes now safely on disk (for a checkpoint).
    std::uint64_t durable_size() {
        flush();
        if (::fsync(fd_) != 0) fail("fsync failed", errno);
        const off_t end = ::lseek(fd_, 0, SEEK_CUR);
        if (end < 0) fail("cannot tell the file size", errno);
        return static_cast<std::uint64_t>(end);
    }

    /// Flushes, fsyncs and renames the temporary file over the target. Throws std::runtime_error
    /// ("<path>: <reason>") on any failure, after removing the temporary file.
    void commit() {
        if (!is_open()) throw detail::io_error(path_, "output file already committed or discarded");
        stream_->flush();
        check_stream("write failed");
        if (::fsync(fd_) != 0) fail("fsync failed", errno);
        const int fd = std::exchange(fd_, -1);
        if (::close(fd) != 0) fail("close failed", errno);
        if (std::rename(temporary_.c_str(), path_.c_str()) != 0)
            fail("cannot rename the temporary file over it", errno);
        temporary_.clear();
        detail::sync_directory(path_.parent_path());
    }

    /// Abandons the output: removes the temporary file (also a resumable one); the target is
    /// untouched. Never throws.
    void discard() noexcept {
        close_quietly();
        if (!temporary_.empty()) {
            ::unlink(temporary_.c_str());
            temporary_.clear();
        }
    }

private:
    struct resumable_tag {};
    atomic_output_file(std::filesystem::path path, resumable_tag) : path_(std::move(path)), resumable_(true) {
        check_target();
        temporary_ = partial_path();
    }
    void release() noexcept {
        if (resumable_) {
            close_quietly();  // keep the partial file for resume()
            temporary_.clear();
        } else {
            discard();
        }
    }
    void check_target() const {
        if (path_.empty()) throw detail::io_error(path_, "empty output path");
        if (path_.filename().empty()) throw detail::io_error(path_, "output path names a directory, not a file");
    }
    void attach() {
        buffer_ = std::make_unique<detail::fd_streambuf>(fd_);
        stream_ = std::make_unique<std::ostream>(buffer_.get());
    }
    void close_quietly() noexcept {
        if (fd_ >= 0) {
            if (stream_) stream_->flush();
            ::close(fd_);
            fd_ = -1;
        }
    }
    [[noreturn]] void fail_open(int error_number) {
        temporary_.clear();
        throw detail::io_error(path_,
                               "cannot create a temporary file in '" +
                                   (path_.parent_path().empty() ? std::string(".") : path_.parent_path().string()) +
                                   "'",
                               error_number);
    }
    void check_stream(const char* reason) {
        if (buffer_->error() != 0) fail(reason, buffer_->error());
        if (!*stream_) fail(reason, 0);
    }
    [[noreturn]] void fail(const std::string& reason, int error_number) {
        discard();
        throw detail::io_error(path_, reason, error_number);
    }

    std::filesystem::path path_;
    std::filesystem::path temporary_;
    int fd_ = -1;
    bool resumable_ = false;
    std::unique_ptr<detail::fd_streambuf> buffer_;
    std::unique_ptr<std::ostream> stream_;
};

/// Removes temporary files that writers of `target` left behind when they were killed (names
/// ".<name>.tmp-<pid>-..." whose process no longer exists on this machine). Returns how many.
/// Resumable ".partial" files are kept: resume() needs them.
inline std::size_t remove_stale_temporaries(const std::filesystem::path& target) {
    const std::string prefix = "." + target.filename().string() + ".tmp-";
    const std::filesystem::path directory =
        target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
    std::size_t removed = 0;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
        const std::string name = entry.path().filename().string();
        if (name.compare(0, prefix.size(), prefix) != 0) continue;
        const std::size_t dash = name.find('-', prefix.size());
        long pid = 0;
        try {
            pid = std::stol(name.substr(prefix.size(), dash - prefix.size()));
        } catch (const std::exception&) {
            continue;
        }
        if (pid <= 0 || (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH)) {
            std::error_code ignored;
            removed += std::filesystem::remove(entry.path(), ignored) ? 1 : 0;
        }
    }
    return removed;
}

/// remove_stale_temporaries for every writer's temporaries in `directory` (".<any>.tmp-<pid>-...").
inline std::size_t remove_stale_temporaries_in(const std::filesystem::path& directory) {
    std::size_t removed = 0;
    std::error_code error;
    std::vector<std::filesystem::path> targets;
    for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
        const std::string name = entry.path().filename().string();
        const std::size_t mark = name.find(".tmp-");
        if (name.size() > 1 && name[0] == '.' && mark != std::string::npos && mark > 1)
            targets.push_back(directory / name.substr(1, mark - 1));
    }
    for (const auto& target : targets) removed += remove_stale_temporaries(target);
    return removed;
}

/// Writes `path` atomically: `write(std::ostream&)` fills a temporary file in the same directory,
/// which is fsynced and renamed over `path`. On any failure the target is untouched and no
/// temporary file is left: I/O failures throw std::runtime_error("<path>: <reason>"); an
/// exception thrown by `write` itself propagates unchanged.
template <class Writer>
void write_atomically(const std::filesystem::path& path, Writer&& write) {
    atomic_output_file file(path);
    std::forward<Writer>(write)(file.stream());
    file.commit();
}

/// Writes `contents` to `path` atomically (see write_atomically).
inline void write_file_atomically(const std::filesystem::path& path, const std::string& contents) {
    write_atomically(
        path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

}  // namespace talus::io
