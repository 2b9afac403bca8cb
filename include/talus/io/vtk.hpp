#pragma once
// VTK XML output for ParaView: one PolyData file (.vtp) per frame, with each particle a vertex
// carrying its diameter, radius, velocity, angular velocity, force, torque, mass, material and id,
// plus a ParaView collection (.pvd) that lists the frames with their simulated times.
//
// ASCII (exact, shortest round-trip numbers) by default; `binary` stores the same doubles as
// base64 inline data (about 11 characters a double instead of up to 24), equally exact. Every file is written
// atomically; the .pvd is rewritten after each frame so it always lists complete frames only.

#include <talus/core/error.hpp>
#include <talus/core/particles.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>
#include <talus/io/particle_fields.hpp>

#include <bit>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace talus::io {

struct vtk_options {
    bool binary = false;  ///< base64 inline binary instead of ASCII
};

namespace detail {

inline void write_base64(std::ostream& out, const unsigned char* data, std::size_t n) {
    static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char quad[4];
    std::size_t i = 0;
    for (; i + 3 <= n; i += 3) {
        const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (std::uint32_t(data[i + 1]) << 8) | data[i + 2];
        quad[0] = alphabet[(v >> 18) & 63], quad[1] = alphabet[(v >> 12) & 63];
        quad[2] = alphabet[(v >> 6) & 63], quad[3] = alphabet[v & 63];
        out.write(quad, 4);
    }
    if (i < n) {
        const std::uint32_t v = (std::uint32_t(data[i]) << 16) | (i + 1 < n ? std::uint32_t(data[i + 1]) << 8 : 0u);
        quad[0] = alphabet[(v >> 18) & 63], quad[1] = alphabet[(v >> 12) & 63];
        quad[2] = i + 1 < n ? alphabet[(v >> 6) & 63] : '=';
        quad[3] = '=';
        out.write(quad, 4);
    }
}

/// Writes one `<DataArray>`: `values` holds components * tuples numbers of type T.
template <class T>
void write_vtk_array(std::ostream& out, const char* vtk_type, const char* name, int components,
                     const std::vector<T>& values, const vtk_options& options, const char* indent = "        ") {
    out << indent << "<DataArray type=\"" << vtk_type << "\" Name=\"" << name << '"';
    if (components != 1) out << " NumberOfComponents=\"" << components << '"';
    out << " NumberOfTuples=\"" << values.size() / static_cast<std::size_t>(components) << '"';  // needed in FieldData
    out << " format=\"" << (options.binary ? "binary" : "ascii") << "\">\n" << indent << "  ";
    if (options.binary) {
        // header_type UInt64: the byte count, then the raw little-endian values, base64 together.
        const std::uint64_t bytes = values.size() * sizeof(T);
        std::vector<unsigned char> block(sizeof bytes + bytes);
        std::memcpy(block.data(), &bytes, sizeof bytes);
        if (bytes) std::memcpy(block.data() + sizeof bytes, values.data(), bytes);
        write_base64(out, block.data(), block.size());
    } else {
        for (std::size_t k = 0; k < values.size(); ++k) {
            if (k) out << ((k % (components * 4)) == 0 ? "\n  " : " ");
            if constexpr (std::is_floating_point_v<T>) {
                write_number(out, static_cast<double>(values[k]));
            } else {
                write_number(out, static_cast<std::int64_t>(values[k]));
            }
        }
    }
    out << '\n' << indent << "</DataArray>\n";
}

inline std::string xml_escape(const std::string& s) {
    std::string r;
    for (char c : s) {
        switch (c) {
            case '&':
                r += "&amp;";
                break;
            case '<':
                r += "&lt;";
                break;
            case '>':
                r += "&gt;";
                break;
            case '"':
                r += "&quot;";
                break;
            default:
                r += c;
        }
    }
    return r;
}

}  // namespace detail

/// Writes the particles as a VTK XML PolyData frame to `out` (field data TimeValue = `time`).
template <class Space>
void write_vtp(std::ostream& out, const particle_set<Space>& p, double time, const vtk_options& options = {}) {
    static_assert(std::endian::native == std::endian::little,
                  "talus::io::write_vtp: binary VTK output assumes little endian");
    const std::size_t n = p.size();
    std::vector<double> points, velocity, spin, force, torque, diameter(n), radius(n), mass(n);
    points.reserve(3 * n), velocity.reserve(3 * n), spin.reserve(3 * n), force.reserve(3 * n), torque.reserve(3 * n);
    std::vector<std::int32_t> material(n);
    std::vector<std::int64_t> id(n), connectivity(n), offsets(n);
    const auto append = [](std::vector<double>& to, const Eigen::Vector3d& v) {
        to.insert(to.end(), v.data(), v.data() + 3);
    };
    for (std::size_t i = 0; i < n; ++i) {
        append(points, detail::as_3d(p.position[i]));
        append(velocity, detail::as_3d(p.velocity[i]));
        append(spin, detail::as_3d(p.angular_velocity[i]));
        append(force, detail::as_3d(p.force[i]));
        append(torque, detail::as_3d(p.torque[i]));
        diameter[i] = 2.0 * p.radius[i];
        radius[i] = p.radius[i];
        mass[i] = p.mass[i];
        material[i] = p.material[i];
        id[i] = p.id[i];
        connectivity[i] = static_cast<std::int64_t>(i);
        offsets[i] = static_cast<std::int64_t>(i + 1);
    }
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        << "  <PolyData>\n    <FieldData>\n";
    detail::write_vtk_array(out, "Float64", "TimeValue", 1, std::vector<double>{time}, options, "      ");
    out << "    </FieldData>\n"
        << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "      <Points>\n";
    detail::write_vtk_array(out, "Float64", "Points", 3, points, options);
    out << "      </Points>\n      <PointData Scalars=\"diameter\" Vectors=\"velocity\">\n";
    detail::write_vtk_array(out, "Float64", "diameter", 1, diameter, options);
    detail::write_vtk_array(out, "Float64", "radius", 1, radius, options);
    detail::write_vtk_array(out, "Float64", "velocity", 3, velocity, options);
    detail::write_vtk_array(out, "Float64", "angular_velocity", 3, spin, options);
    detail::write_vtk_array(out, "Float64", "force", 3, force, options);
    detail::write_vtk_array(out, "Float64", "torque", 3, torque, options);
    detail::write_vtk_array(out, "Float64", "mass", 1, mass, options);
    detail::write_vtk_array(out, "Int32", "material", 1, material, options);
    detail::write_vtk_array(out, "Int64", "id", 1, id, options);
    out << "      </PointData>\n      <Verts>\n";
    detail::write_vtk_array(out, "Int64", "connectivity", 1, connectivity, options);
    detail::write_vtk_array(out, "Int64", "offsets", 1, offsets, options);
    out << "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n";
}

/// Writes one .vtp frame file atomically.
template <class Space>
void write_vtp(const std::filesystem::path& path, const particle_set<Space>& p, double time,
               const vtk_options& options = {}) {
    write_atomically(path, [&](std::ostream& out) { write_vtp(out, p, time, options); });
}

/// One entry of a ParaView collection: a frame file (relative to the .pvd) and its time.
struct vtk_frame {
    double time;
    std::string file;
};

/// Writes a ParaView .pvd collection atomically.
inline void write_pvd(const std::filesystem::path& path, const std::vector<vtk_frame>& frames) {
    write_atomically(path, [&](std::ostream& out) {
        out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
            << "  <Collection>\n";
        for (const auto& f : frames) {
            out << "    <DataSet timestep=\"";
            write_number(out, f.time);
            out << "\" part=\"0\" file=\"" << detail::xml_escape(f.file) << "\"/>\n";
        }
        out << "  </Collection>\n</VTKFile>\n";
    });
}

/// Reads the frames of a .pvd written by write_pvd (for resuming a series and for tests).
/// Throws talus::invalid_parameter naming the file for anything else.
inline std::vector<vtk_frame> read_pvd(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw invalid_parameter(path.string(), "cannot open the .pvd file for reading");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("<VTKFile type=\"Collection\"") == std::string::npos ||
        text.find("</VTKFile>") == std::string::npos) {
        throw invalid_parameter(path.string(), "not a complete ParaView collection (.pvd) file");
    }
    std::vector<vtk_frame> frames;
    const auto attribute = [&](std::size_t from, std::size_t to, const std::string& name) {
        const std::size_t at = text.find(name + "=\"", from);
        if (at == std::string::npos || at > to) throw invalid_parameter(path.string(), "DataSet without " + name);
        const std::size_t start = at + name.size() + 2, stop = text.find('"', start);
        return text.substr(start, stop - start);
    };
    for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
        const std::size_t end = text.find("/>", at);
        if (end == std::string::npos) throw invalid_parameter(path.string(), "unterminated DataSet element");
        vtk_frame f{};
        if (!parse_number(attribute(at, end, "timestep"), f.time))
            throw invalid_parameter(path.string(), "bad timestep");
        f.file = attribute(at, end, "file");
        frames.push_back(std::move(f));
    }
    return frames;
}

/// A time series of frames for ParaView: `<dir>/vtk/<name>_<frame>.vtp` and `<dir>/<name>.pvd`.
class vtk_series {
public:
    /// Starts a series (creates `<dir>/vtk/`). Pass the frames of an interrupted run (e.g. from
    /// read_pvd or a checkpoint) to continue it; later frames are numbered after them.
    explicit vtk_series(std::filesystem::path directory, std::string name = "particles", vtk_options options = {},
                        std::vector<vtk_frame> existing = {})
        : directory_(std::move(directory)), name_(std::move(name)), options_(options), frames_(std::move(existing)) {
        std::error_code error;
        std::filesystem::create_directories(directory_ / "vtk", error);
        if (error)
            throw detail::io_error(directory_ / "vtk", "cannot create the VTK frame directory: " + error.message());
    }

    /// Writes the next frame and rewrites the collection; returns the frame's path.
    template <class Space>
    std::filesystem::path write_frame(const particle_set<Space>& p, double time) {
        char number[32];
        std::snprintf(number, sizeof number, "_%06zu.vtp", frames_.size());
        const std::string relative = "vtk/" + name_ + number;
        const auto path = directory_ / relative;
        write_vtp(path, p, time, options_);
        frames_.push_back({time, relative});
        write_pvd(pvd_path(), frames_);
        return path;
    }

    std::filesystem::path pvd_path() const { return directory_ / (name_ + ".pvd"); }
    const std::vector<vtk_frame>& frames() const noexcept { return frames_; }

private:
    std::filesystem::path directory_;
    std::string name_;
    vtk_options options_;
    std::vector<vtk_frame> frames_;
};

}  // namespace talus::io
