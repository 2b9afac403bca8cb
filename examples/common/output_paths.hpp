#pragma once
// The programs' file arguments checked before any work: a refusal (talus::invalid_parameter naming
// the flag) then costs nothing and leaves nothing half-written, instead of a filesystem error
// after an hour's run.
#include <talus/core/error.hpp>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

namespace talus_programs {

/// Why no new file can be made in the directory `dir` ("" when one can): made and removed, since
/// only trying tells (permissions, ACLs, read-only mounts, root).
inline std::string file_creation_problem(const std::filesystem::path& dir) {
    const std::filesystem::path probe = dir / (".write-probe-" + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0) return std::strerror(errno);
    ::close(fd);
    ::unlink(probe.c_str());
    return {};
}

/// A file the program reads: it must be a readable file, not a directory.
inline void check_input_file(const std::string& flag, const std::filesystem::path& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw talus::invalid_parameter(flag, "'" + path.string() + "' is a directory, not a file");
    if (!std::ifstream(path)) throw talus::invalid_parameter(flag, "cannot read '" + path.string() + "'");
}

/// The directory the program writes into: made (with its parents) when missing; refused when it
/// is a file, cannot be made, or cannot take new files.
inline void prepare_output_directory(const std::string& flag, const std::filesystem::path& dir) {
    std::error_code ec;
    if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
        throw talus::invalid_parameter(flag, "'" + dir.string() + "' is a file, not a directory");
    std::filesystem::create_directories(dir, ec);
    if (ec) throw talus::invalid_parameter(flag, "cannot create directory '" + dir.string() + "': " + ec.message());
    if (const auto problem = file_creation_problem(dir); !problem.empty())
        throw talus::invalid_parameter(flag, "cannot write in '" + dir.string() + "': " + problem);
}

/// A file the program writes at the end (atomically, through a temporary file beside it): refused
/// when it is a directory, or its directory is missing or cannot take new files.
inline void check_output_file(const std::string& flag, const std::filesystem::path& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw talus::invalid_parameter(flag, "'" + file.string() + "' is a directory, not a file");
    const std::filesystem::path dir = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    if (!std::filesystem::is_directory(dir, ec))
        throw talus::invalid_parameter(flag, std::filesystem::exists(dir, ec)
                                                 ? "'" + dir.string() + "' is not a directory"
                                                 : "directory '" + dir.string() + "' does not exist");
    if (const auto problem = file_creation_problem(dir); !problem.empty())
        throw talus::invalid_parameter(flag, "cannot write in '" + dir.string() + "': " + problem);
}

}  // namespace talus_programs
