#pragma once
// Files for the I/O tests: a fresh, empty scratch directory per test case under the build tree
// (removed afterwards), and whole-file reads and writes.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

namespace talus_test {

struct scratch_dir {
    std::filesystem::path path;
    /// TALUS_BINARY_DIR/`area`/`name`, emptied.
    scratch_dir(const std::string& area, const std::string& name)
        : path(std::filesystem::path(TALUS_BINARY_DIR) / area / name) {
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    scratch_dir(const scratch_dir&) = delete;
    scratch_dir& operator=(const scratch_dir&) = delete;
    ~scratch_dir() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
    /// Names of all entries, sorted (to detect stray temporary files).
    std::vector<std::string> entries() const {
        std::vector<std::string> names;
        for (const auto& e : std::filesystem::directory_iterator(path)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    std::size_t entry_count() const { return entries().size(); }
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void spit(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream out(p, std::ios::binary);
    out << bytes;
}

}  // namespace talus_test
