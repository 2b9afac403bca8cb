#pragma once
// A small binary container for checkpoints: named records of raw numbers, a kind and a version
// chosen by the application, and a checksum. Values are stored as their exact bytes, so a state
// written and read back is bit-identical; the file is written atomically.
//
// Layout (little endian):
//   "TALUSARC" | u32 container version | u32 length, kind | u32 application version |
//   records: u32 length, name | u8 type | u64 count | count values |
//   "END." | u64 record count | u64 FNV-1a 64 of every byte before it
//
// The reader checks the magic, container version, kind, application version, record structure
// and checksum, and names the file and the problem in a talus::invalid_parameter when anything is
// off (foreign, truncated, corrupt, or a checkpoint of another program or version).

#include <talus/core/error.hpp>
#include <talus/core/hash.hpp>
#include <talus/core/particles.hpp>
#include <talus/io/atomic_file.hpp>

#include <Eigen/Core>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace talus::io {

namespace detail {

static_assert(std::endian::native == std::endian::little, "talus::io archives assume a little-endian machine");

inline constexpr std::string_view archive_magic = "TALUSARC";
inline constexpr std::string_view archive_end = "END.";
inline constexpr std::uint32_t archive_container_version = 1;

/// Type codes of the record values.
template <class T>
constexpr std::uint8_t archive_type_code() {
    if constexpr (std::is_same_v<T, double>) return 1;
    else if constexpr (std::is_same_v<T, std::int64_t>) return 2;
    else if constexpr (std::is_same_v<T, std::uint64_t>) return 3;
    else if constexpr (std::is_same_v<T, std::uint32_t>) return 4;
    else if constexpr (std::is_same_v<T, std::uint16_t>) return 5;
    else if constexpr (std::is_same_v<T, std::uint8_t>) return 6;
    else if constexpr (std::is_same_v<T, std::int32_t>) return 7;
    else static_assert(sizeof(T) == 0, "talus::io::archive stores double, int32/64, uint8/16/32/64 only");
}

inline std::size_t archive_type_size(std::uint8_t code) {
    switch (code) {
        case 1:
        case 2:
        case 3:
            return 8;
        case 4:
        case 7:
            return 4;
        case 5:
            return 2;
        case 6:
            return 1;
        default:
            return 0;
    }
}

inline const char* archive_type_name(std::uint8_t code) {
    switch (code) {
        case 1:
            return "double";
        case 2:
            return "int64";
        case 3:
            return "uint64";
        case 4:
            return "uint32";
        case 5:
            return "uint16";
        case 6:
            return "uint8";
        case 7:
            return "int32";
        default:
            return "unknown";
    }
}

inline std::uint64_t archive_checksum(std::string_view bytes) {
    return fnv1a64(bytes);
}

}  // namespace detail

/// Collects records in memory, then writes them atomically with write(path).
class archive_writer {
public:
    archive_writer(std::string kind, std::uint32_t version) : kind_(std::move(kind)), version_(version) {
        append(detail::archive_magic.data(), detail::archive_magic.size());
        put_raw(detail::archive_container_version);
        put_string(kind_);
        put_raw(version_);
    }

    /// Stores `values` under `name` (names must be unique).
    template <class T>
    void put(const std::string& name, std::span<const T> values) {
        if (!names_.emplace(name, true).second)
            throw invalid_parameter("archive record '" + name + "'", "stored twice");
        put_string(name);
        put_raw(detail::archive_type_code<T>());
        put_raw(static_cast<std::uint64_t>(values.size()));
        if (!values.empty()) append(values.data(), values.size() * sizeof(T));
        ++records_;
    }
    template <class T>
    void put(const std::string& name, const std::vector<T>& values) {
        put(name, std::span<const T>(values));
    }
    /// One value.
    template <class T>
        requires std::is_arithmetic_v<T>
    void put(const std::string& name, T value) {
        put(name, std::span<const T>(&value, 1));
    }
    void put(const std::string& name, const std::string& text) {
        put(name, std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    }
    /// Fixed-size Eigen vectors (positions, velocities): stored as their doubles, flat.
    template <int Dim>
    void put(const std::string& name, const std::vector<Eigen::Matrix<double, Dim, 1>>& vectors) {
        std::vector<double> flat;
        flat.reserve(vectors.size() * Dim);
        for (const auto& v : vectors) flat.insert(flat.end(), v.data(), v.data() + Dim);
        put(name, std::span<const double>(flat));
    }

    /// The complete file contents (header, records, footer with checksum).
    std::string bytes() const {
        std::string out = buffer_;
        out.append(detail::archive_end.data(), detail::archive_end.size());
        const std::uint64_t count = records_;
        out.append(reinterpret_cast<const char*>(&count), sizeof count);
        const std::uint64_t checksum = detail::archive_checksum(out);
        out.append(reinterpret_cast<const char*>(&checksum), sizeof checksum);
        return out;
    }

    /// Writes the archive atomically (temporary file, fsync, rename).
    void write(const std::filesystem::path& path) const { write_file_atomically(path, bytes()); }

private:
    void append(const void* data, std::size_t n) { buffer_.append(static_cast<const char*>(data), n); }
    template <class T>
    void put_raw(T v) {
        append(&v, sizeof v);
    }
    void put_string(const std::string& s) {
        put_raw(static_cast<std::uint32_t>(s.size()));
        append(s.data(), s.size());
    }

    std::string kind_;
    std::uint32_t version_;
    std::string buffer_;
    std::uint64_t records_ = 0;
    std::map<std::string, bool> names_;
};

/// Reads and verifies an archive; records are then fetched by name and type.
class archive_reader {
public:
    /// Reads `path`, requiring kind == `kind` and version == `version`.
    archive_reader(const std::filesystem::path& path, const std::string& kind, std::uint32_t version) : path_(path) {
        std::ifstream in(path, std::ios::binary);
        if (!in) fail("cannot open the file for reading");
        bytes_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (in.bad()) fail("read error");
        if (bytes_.size() < detail::archive_magic.size() ||
            std::string_view(bytes_).substr(0, detail::archive_magic.size()) != detail::archive_magic) {
            fail(bytes_.empty() ? "empty file, not a " + kind : "not a " + kind + " (unknown file format)");
        }
        // Footer and checksum first: a truncated or corrupt file is reported as such.
        constexpr std::size_t footer = 4 + 8 + 8;
        if (bytes_.size() < detail::archive_magic.size() + footer ||
            std::string_view(bytes_).substr(bytes_.size() - footer, 4) != detail::archive_end) {
            fail("truncated (no end marker)");
        }
        std::uint64_t stored_checksum, record_count;
        std::memcpy(&record_count, bytes_.data() + bytes_.size() - 16, 8);
        std::memcpy(&stored_checksum, bytes_.data() + bytes_.size() - 8, 8);
        if (detail::archive_checksum(std::string_view(bytes_).substr(0, bytes_.size() - 8)) != stored_checksum) {
            fail("checksum mismatch: the file is corrupted");
        }
        position_ = detail::archive_magic.size();
        const auto container = raw<std::uint32_t>();
        if (container != detail::archive_container_version) {
            fail("archive container version " + std::to_string(container) + ", this talus reads version " +
                 std::to_string(detail::archive_container_version));
        }
        kind_ = string();
        version_ = raw<std::uint32_t>();
        if (kind_ != kind) fail("is a '" + kind_ + "', expected a '" + kind + "'");
        if (version_ != version) {
            fail(kind + " format version " + std::to_string(version_) + ", this program reads version " +
                 std::to_string(version));
        }
        const std::size_t end = bytes_.size() - footer;
        for (std::uint64_t r = 0; r < record_count; ++r) {
            const std::string name = string();
            const auto type = raw<std::uint8_t>();
            const auto count = raw<std::uint64_t>();
            const std::size_t size = detail::archive_type_size(type);
            if (position_ > end) fail("malformed: record '" + name + "' overlaps the end marker");
            if (size == 0) fail("record '" + name + "' has an unknown type code " + std::to_string(type));
            if (count > (end - position_) / size) fail("record '" + name + "' runs past the end of the file");
            records_[name] = record{type, static_cast<std::size_t>(count), position_};
            position_ += static_cast<std::size_t>(count) * size;
        }
        if (position_ != end) fail("malformed: " + std::to_string(end - position_) + " stray bytes after the records");
    }

    const std::string& kind() const noexcept { return kind_; }
    std::uint32_t version() const noexcept { return version_; }
    bool contains(const std::string& name) const { return records_.count(name) != 0; }

    /// All values of record `name`; throws talus::invalid_parameter when missing or of another type.
    template <class T>
    std::vector<T> get_vector(const std::string& name) const {
        const record& r = find<T>(name);
        std::vector<T> values(r.count);
        if (r.count) std::memcpy(values.data(), bytes_.data() + r.offset, r.count * sizeof(T));
        return values;
    }
    /// Record `name` of exactly `expected` values (a size check for per-particle arrays).
    template <class T>
    std::vector<T> get_vector(const std::string& name, std::size_t expected) const {
        auto values = get_vector<T>(name);
        if (values.size() != expected) {
            fail_record(name, "has " + std::to_string(values.size()) + " values, expected " + std::to_string(expected));
        }
        return values;
    }
    /// A single value.
    template <class T>
    T get(const std::string& name) const {
        return get_vector<T>(name, 1)[0];
    }
    std::string get_string(const std::string& name) const {
        const auto chars = get_vector<std::uint8_t>(name);
        return std::string(chars.begin(), chars.end());
    }
    /// Fixed-size Eigen vectors stored with archive_writer::put; `expected` vectors.
    template <int Dim>
    std::vector<Eigen::Matrix<double, Dim, 1>> get_vectors(const std::string& name, std::size_t expected) const {
        const auto flat = get_vector<double>(name, expected * Dim);
        std::vector<Eigen::Matrix<double, Dim, 1>> vectors(expected);
        for (std::size_t i = 0; i < expected; ++i)
            std::memcpy(vectors[i].data(), flat.data() + i * Dim, Dim * sizeof(double));
        return vectors;
    }

private:
    struct record {
        std::uint8_t type;
        std::size_t count;
        std::size_t offset;
    };

    template <class T>
    const record& find(const std::string& name) const {
        const auto it = records_.find(name);
        if (it == records_.end()) fail_record(name, "is missing");
        if (it->second.type != detail::archive_type_code<T>()) {
            fail_record(name, std::string("holds ") + detail::archive_type_name(it->second.type) + ", expected " +
                                  detail::archive_type_name(detail::archive_type_code<T>()));
        }
        return it->second;
    }
    template <class T>
    T raw() {
        if (bytes_.size() - position_ < sizeof(T)) fail("truncated");
        T v;
        std::memcpy(&v, bytes_.data() + position_, sizeof v);
        position_ += sizeof v;
        return v;
    }
    std::string string() {
        const auto n = raw<std::uint32_t>();
        if (bytes_.size() - position_ < n) fail("truncated");
        std::string s = bytes_.substr(position_, n);
        position_ += n;
        return s;
    }
    [[noreturn]] void fail(const std::string& problem) const { throw invalid_parameter(path_.string(), problem); }
    [[noreturn]] void fail_record(const std::string& name, const std::string& problem) const {
        throw invalid_parameter(path_.string(), "record '" + name + "' " + problem);
    }

    std::filesystem::path path_;
    std::string bytes_;
    std::size_t position_ = 0;
    std::string kind_;
    std::uint32_t version_ = 0;
    std::map<std::string, record> records_;
};

/// Stores every array of a particle set under "<prefix>.<array>" (exact bytes).
template <class Space>
void put_particles(archive_writer& w, const std::string& prefix, const particle_set<Space>& p) {
    w.put(prefix + ".count", static_cast<std::uint64_t>(p.size()));
    w.put(prefix + ".position", p.position);
    w.put(prefix + ".velocity", p.velocity);
    w.put(prefix + ".angle", p.angle);
    w.put(prefix + ".angular_velocity", p.angular_velocity);
    w.put(prefix + ".force", p.force);
    w.put(prefix + ".torque", p.torque);
    w.put(prefix + ".radius", p.radius);
    w.put(prefix + ".mass", p.mass);
    w.put(prefix + ".inverse_mass", p.inverse_mass);
    w.put(prefix + ".inverse_inertia", p.inverse_inertia);
    w.put(prefix + ".material", p.material);
    w.put(prefix + ".id", p.id);
}

/// The particle set stored by put_particles under `prefix`, bit for bit.
template <class Space>
particle_set<Space> get_particles(const archive_reader& r, const std::string& prefix) {
    using angular = typename Space::angular;
    const auto n = static_cast<std::size_t>(r.get<std::uint64_t>(prefix + ".count"));
    const auto angular_array = [&](const std::string& name) {
        if constexpr (std::is_same_v<angular, double>) {
            return r.get_vector<double>(name, n);
        } else {
            return r.get_vectors<3>(name, n);
        }
    };
    particle_set<Space> p;
    p.position = r.get_vectors<Space::dim>(prefix + ".position", n);
    p.velocity = r.get_vectors<Space::dim>(prefix + ".velocity", n);
    p.angle = angular_array(prefix + ".angle");
    p.angular_velocity = angular_array(prefix + ".angular_velocity");
    p.force = r.get_vectors<Space::dim>(prefix + ".force", n);
    p.torque = angular_array(prefix + ".torque");
    p.radius = r.get_vector<double>(prefix + ".radius", n);
    p.mass = r.get_vector<double>(prefix + ".mass", n);
    p.inverse_mass = r.get_vector<double>(prefix + ".inverse_mass", n);
    p.inverse_inertia = r.get_vector<double>(prefix + ".inverse_inertia", n);
    p.material = r.get_vector<std::uint16_t>(prefix + ".material", n);
    p.id = r.get_vector<std::uint32_t>(prefix + ".id", n);
    return p;
}

}  // namespace talus::io
