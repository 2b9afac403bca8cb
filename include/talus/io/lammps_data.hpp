#pragma once
// LAMMPS data files (atom_style sphere): how a settled bed is saved, reloaded, and handed to LAMMPS.
//
// Layout written (read by LAMMPS `read_data` with `atom_style sphere`):
//
//     <title>
//     # talus lammps_data 1: atom_style sphere, units si
//     <N> atoms
//     <T> atom types
//     <xlo> <xhi> xlo xhi
//     <ylo> <yhi> ylo yhi
//     <zlo> <zhi> zlo zhi
//     Atoms # sphere
//     <id> <type> <diameter> <density> <x> <y> <z> 0 0 0
//     Velocities
//     <id> <vx> <vy> <vz> <wx> <wy> <wz>
//     # talus end: fnv1a64 <16 hex digits> over all bytes above this line
//
// Numbers are the shortest text that parses back to the same double, so a write/read round trip
// is bit-identical. The two "# talus" comment lines (ignored by LAMMPS) mark the file as ours: when
// the first is present the reader insists on the second and its checksum, which catches truncation
// and corruption anywhere in the file. Files without them (e.g. from LAMMPS `write_data`) are read
// with the structural checks alone.
//
// Mass convention. LAMMPS (checked with Debian's lmp 20220106, units si, dimension 2, atom_style
// sphere) sets mass = density * 4/3 pi r^3 from a data file, also in 2D: a 2D simulation does not
// switch to the disc area. talus's body::sphere uses the same m = 4/3 pi r^3 rho and I = 2/5 m r^2,
// so the density column is a real density and LAMMPS computes the same masses.

#include <talus/core/error.hpp>
#include <talus/core/hash.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/space.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace talus::io {

/// One atom of a LAMMPS atom_style sphere data file (SI units). `id` >= 1, `type` in 1..atom_types.
struct lammps_atom {
    std::uint32_t id;
    int type;
    double diameter;
    double density;
    Eigen::Vector3d position;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
    std::array<int, 3> image{};  ///< LAMMPS image flags (periodic wraps); 0 for talus beds
    std::size_t line = 0;        ///< its line in the file read (for messages); 0 when not read
};

/// A LAMMPS data file: title line, orthogonal box [lower, upper), atom types, atoms.
struct lammps_data {
    std::string title;
    std::array<double, 3> lower{}, upper{};
    int atom_types = 2;
    std::vector<lammps_atom> atoms;
};

/// The talus convention for types in beds: 1 = bed disc, 2 = intruder.
inline constexpr int lammps_type_bed = 1;
inline constexpr int lammps_type_intruder = 2;

namespace detail {

inline constexpr std::string_view lammps_data_marker = "# talus lammps_data 1";
inline constexpr std::string_view lammps_data_footer = "# talus end: fnv1a64 ";
inline constexpr std::string_view lammps_data_footer_tail = " over all bytes above this line";

/// Sphere volume exactly as body_model{body::sphere}.mass evaluates it (same operation order), so
/// that density * volume reproduces a mass bit for bit.
inline double sphere_mass(double radius, double density) { return body_model{}.mass(radius, density); }

/// A density d for which sphere_mass(radius, d) == mass exactly when one exists near mass/V
/// (always, for a mass that was computed as sphere_mass(radius, rho)); else the nearest.
inline double density_for_mass(double radius, double mass) {
    const double estimate = mass / sphere_mass(radius, 1.0);
    double best = estimate;
    double best_error = std::abs(sphere_mass(radius, estimate) - mass);
    double up = estimate, down = estimate;
    for (int step = 0; step < 64 && best_error != 0.0; ++step) {
        up = std::nextafter(up, std::numeric_limits<double>::infinity());
        down = std::nextafter(down, 0.0);
        for (double candidate : {up, down}) {
            const double error = std::abs(sphere_mass(radius, candidate) - mass);
            if (error < best_error) {
                best = candidate;
                best_error = error;
            }
        }
    }
    return best;
}

inline void write_vector(std::ostream& out, const Eigen::Vector3d& v) {
    for (int c = 0; c < 3; ++c) {
        out << ' ';
        write_number(out, v[c]);
    }
}

/// Reader state: the file's lines and where we are, for messages "<file>:<line>: <problem>".
class line_reader {
public:
    line_reader(std::filesystem::path path, std::string text) : path_(std::move(path)), text_(std::move(text)) {}

    /// Next line without its newline; false at the end of the file.
    bool next(std::string_view& line) {
        if (position_ >= text_.size()) return false;
        const std::size_t end = text_.find('\n', position_);
        const std::size_t stop = end == std::string::npos ? text_.size() : end;
        line_start_ = position_;
        line = std::string_view(text_).substr(position_, stop - position_);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        position_ = end == std::string::npos ? text_.size() : end + 1;
        ++line_number_;
        return true;
    }
    /// Next line that is not blank once its comment is stripped; its content (comment removed,
    /// trimmed) goes to `content`, the raw line to `raw`.
    bool next_content(std::string_view& content, std::string_view& raw) {
        while (next(raw)) {
            content = trim(strip_comment(raw));
            if (!content.empty()) return true;
        }
        return false;
    }
    /// Puts the last line back (one line of look-ahead).
    void unread() {
        position_ = line_start_;
        --line_number_;
    }
    std::size_t line_number() const noexcept { return line_number_; }
    std::size_t offset() const noexcept { return position_; }
    const std::string& text() const noexcept { return text_; }

    [[noreturn]] void fail(const std::string& problem) const {
        throw invalid_parameter(path_.string() + ":" + std::to_string(line_number_), problem);
    }
    [[noreturn]] void fail_file(const std::string& problem) const { throw invalid_parameter(path_.string(), problem); }
    [[noreturn]] void fail_at(std::size_t line, const std::string& problem) const {
        throw invalid_parameter(path_.string() + ":" + std::to_string(line), problem);
    }

    static std::string_view strip_comment(std::string_view line) {
        const std::size_t hash = line.find('#');
        return hash == std::string_view::npos ? line : line.substr(0, hash);
    }
    static std::string_view trim(std::string_view s) {
        const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
        while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
        while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
        return s;
    }
    static std::vector<std::string_view> split(std::string_view s) {
        std::vector<std::string_view> words;
        std::size_t i = 0;
        while (i < s.size()) {
            while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
            const std::size_t start = i;
            while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
            if (i > start) words.push_back(s.substr(start, i - start));
        }
        return words;
    }

    double real(std::string_view word, const char* what) const {
        double v;
        if (!parse_number(word, v)) fail(std::string("bad ") + what + " '" + std::string(word) + "' (not a number)");
        if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
        return v;
    }
    template <class Integer>
    Integer integer(std::string_view word, const char* what) const {
        Integer v;
        if (!parse_integer(word, v)) fail(std::string("bad ") + what + " '" + std::string(word) + "' (not an integer)");
        return v;
    }

private:
    std::filesystem::path path_;
    std::string text_;
    std::size_t position_ = 0, line_start_ = 0, line_number_ = 0;
};

inline bool is_section_keyword(std::string_view content) {
    const auto words = line_reader::split(content);
    if (words.empty()) return false;
    static constexpr std::string_view sections[] = {
        "Atoms", "Velocities", "Masses", "Ellipsoids", "Lines", "Triangles", "Bodies", "Bonds", "Angles",
        "Dihedrals", "Impropers", "Pair", "PairIJ", "Bond", "Angle", "Dihedral", "Improper", "BondBond",
        "BondAngle", "MiddleBondTorsion", "EndBondTorsion", "AngleTorsion", "AngleAngleTorsion", "BondBond13",
        "AngleAngle"};
    return std::find(std::begin(sections), std::end(sections), words.front()) != std::end(sections);
}

inline void check_box(const lammps_data& d, const std::string& where) {
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(d.lower[c]) || !std::isfinite(d.upper[c]) || !(d.lower[c] < d.upper[c])) {
            throw invalid_parameter(where, std::string("box bounds ") + "xyz"[c] + "lo < " + "xyz"[c] +
                                               "hi must be finite and increasing, got " + format_number(d.lower[c]) +
                                               " " + format_number(d.upper[c]));
        }
    }
}

inline bool inside_box(const lammps_data& d, const Eigen::Vector3d& x) {
    for (int c = 0; c < 3; ++c) {
        if (!(x[c] >= d.lower[c] && x[c] <= d.upper[c])) return false;
    }
    return true;
}

}  // namespace detail

/// Writes `data` to `path` atomically (temporary file, fsync, rename) in the layout above, with a
/// Velocities section and the talus checksum. Throws talus::invalid_parameter naming the file for
/// data LAMMPS would refuse (bad box, atom outside it, duplicate id, bad type, non-positive
/// diameter or density, non-finite values) and std::runtime_error for I/O failures.
inline void write_lammps_data(const std::filesystem::path& path, const lammps_data& data) {
    const std::string where = path.string();
    detail::check_box(data, where + ": box");
    if (data.atom_types < 1) throw invalid_parameter(where + ": atom_types", "must be at least 1");
    if (data.title.find('\n') != std::string::npos || data.title.find('\r') != std::string::npos) {
        throw invalid_parameter(where + ": title", "must be one line");
    }
    {
        std::vector<std::uint32_t> ids;
        ids.reserve(data.atoms.size());
        for (const auto& a : data.atoms) {
            const std::string atom = where + ": atom " + std::to_string(a.id);
            if (a.id == 0) throw invalid_parameter(where + ": atom id", "LAMMPS atom ids start at 1, got 0");
            require_integer_in_range(atom + " type", a.type, 1, static_cast<long long>(data.atom_types));
            require_positive(atom + " diameter", a.diameter);
            require_positive(atom + " density", a.density);
            if (!a.position.allFinite() || !a.velocity.allFinite() || !a.angular_velocity.allFinite()) {
                throw invalid_parameter(atom, "position, velocity and angular velocity must be finite");
            }
            if (!detail::inside_box(data, a.position)) {
                throw invalid_parameter(atom + " position", "lies outside the box (LAMMPS would lose the atom)");
            }
            ids.push_back(a.id);
        }
        std::sort(ids.begin(), ids.end());
        const auto duplicate = std::adjacent_find(ids.begin(), ids.end());
        if (duplicate != ids.end()) throw invalid_parameter(where + ": atom id", "duplicate id " + std::to_string(*duplicate));
    }

    std::ostringstream body;
    body << (data.title.empty() ? std::string("LAMMPS data file written by talus") : data.title) << '\n'
         << detail::lammps_data_marker << ": atom_style sphere, units si\n\n"
         << data.atoms.size() << " atoms\n"
         << data.atom_types << " atom types\n\n";
    const char* axis_names[] = {"xlo xhi", "ylo yhi", "zlo zhi"};
    for (int c = 0; c < 3; ++c) {
        write_number(body, data.lower[c]);
        body << ' ';
        write_number(body, data.upper[c]);
        body << ' ' << axis_names[c] << '\n';
    }
    body << "\nAtoms # sphere\n\n";
    for (const auto& a : data.atoms) {
        body << a.id << ' ' << a.type << ' ';
        write_number(body, a.diameter);
        body << ' ';
        write_number(body, a.density);
        detail::write_vector(body, a.position);
        body << ' ' << a.image[0] << ' ' << a.image[1] << ' ' << a.image[2] << '\n';
    }
    body << "\nVelocities\n\n";
    for (const auto& a : data.atoms) {
        body << a.id;
        detail::write_vector(body, a.velocity);
        detail::write_vector(body, a.angular_velocity);
        body << '\n';
    }
    body << '\n';
    const std::string text = std::move(body).str();
    const std::string footer = std::string(detail::lammps_data_footer) + hex16(fnv1a64(text)) +
                               std::string(detail::lammps_data_footer_tail) + '\n';
    write_atomically(path, [&](std::ostream& out) {
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
        out.write(footer.data(), static_cast<std::streamsize>(footer.size()));
    });
}

/// Reads a LAMMPS atom_style sphere data file (orthogonal box; header keywords `atoms`,
/// `atom types`, `xlo xhi`, `ylo yhi`, `zlo zhi`; sections Atoms and optional Velocities).
/// Strict: anything corrupt, truncated, inconsistent or of another atom style throws
/// talus::invalid_parameter whose message names the file and line ("<file>:<line>: <problem>").
inline lammps_data read_lammps_data(const std::filesystem::path& path) {
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw invalid_parameter(path.string(), "cannot open the LAMMPS data file for reading");
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        if (in.bad()) throw invalid_parameter(path.string(), "read error");
    }
    if (text.empty()) throw invalid_parameter(path.string(), "empty file, not a LAMMPS data file");
    if (text.find('\0') != std::string::npos) throw invalid_parameter(path.string(), "binary data, not a LAMMPS data file");

    detail::line_reader in(path, std::move(text));
    lammps_data data;
    std::string_view raw, content;
    in.next(raw);
    data.title = std::string(detail::line_reader::trim(raw));

    // Our files carry a checksum of everything above the footer: verify it before parsing so that a
    // corrupt file is reported as such rather than by whichever number happens to break.
    bool talus_file = false;
    if (in.next(raw)) {
        talus_file = raw.substr(0, detail::lammps_data_marker.size()) == detail::lammps_data_marker;
        in.unread();
    }
    if (talus_file) {
        const std::string& all = in.text();
        const std::size_t footer = all.rfind(detail::lammps_data_footer);
        if (footer == std::string::npos || (footer > 0 && all[footer - 1] != '\n')) {
            in.fail_file("truncated: this talus bed file lacks its final '# talus end' line");
        }
        const std::string_view rest =
            detail::line_reader::trim(std::string_view(all).substr(footer + detail::lammps_data_footer.size()));
        const std::string expected = hex16(fnv1a64(std::string_view(all).substr(0, footer)));
        if (rest != expected + std::string(detail::lammps_data_footer_tail)) {
            in.fail_file("checksum mismatch: the file is corrupted or was edited (for deliberate edits delete both "
                         "'# talus' comment lines)");
        }
    }

    // Header.
    long long atom_count = -1;
    bool have_types = false;
    std::array<bool, 3> have_axis{};
    while (in.next_content(content, raw)) {
        if (detail::is_section_keyword(content)) {
            in.unread();
            break;
        }
        const auto w = detail::line_reader::split(content);
        if (w.size() == 2 && w[1] == "atoms") {
            atom_count = in.integer<long long>(w[0], "atom count");
            if (atom_count < 0 || atom_count > std::numeric_limits<std::uint32_t>::max()) in.fail("atom count out of range");
        } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
            data.atom_types = in.integer<int>(w[0], "atom type count");
            if (data.atom_types < 1) in.fail("atom type count must be at least 1");
            have_types = true;
        } else if (w.size() == 4 && (std::string(w[2]) + ' ' + std::string(w[3]) == "xlo xhi" ||
                                     std::string(w[2]) + ' ' + std::string(w[3]) == "ylo yhi" ||
                                     std::string(w[2]) + ' ' + std::string(w[3]) == "zlo zhi")) {
            const int axis = w[2][0] - 'x';
            data.lower[axis] = in.real(w[0], "box bound");
            data.upper[axis] = in.real(w[1], "box bound");
            if (!(data.lower[axis] < data.upper[axis])) in.fail("box bound lo must be below hi");
            have_axis[axis] = true;
        } else if (w.size() == 6 && w[3] == "xy") {
            in.fail("triclinic boxes are not supported");
        } else if (w.size() >= 2 && w[0] == "0") {
            // "0 bonds", "0 extra bond per atom", ...: harmless zero counts LAMMPS may write.
        } else {
            in.fail("unexpected header line '" + std::string(content) +
                    "' (not a LAMMPS atom_style sphere data file?)");
        }
    }
    if (atom_count < 0) in.fail_file("not a LAMMPS data file: the header has no 'N atoms' line");
    if (!have_types) in.fail_file("the header has no 'N atom types' line");
    for (int c = 0; c < 3; ++c) {
        if (!have_axis[c]) in.fail_file(std::string("the header has no '") + "xyz"[c] + "lo " + "xyz"[c] + "hi' line");
    }

    // Sections.
    bool have_atoms = false, have_velocities = false;
    std::unordered_map<std::uint32_t, std::size_t> index_of_id;
    const auto count_mismatch = [&](const char* section, long long lines) {
        return "the header says " + std::to_string(atom_count) + " atoms, the " + section + " section has " +
               std::to_string(lines) + " lines";
    };
    const auto read_section_lines = [&](const char* section, auto&& parse_line) {
        for (long long k = 0; k < atom_count; ++k) {
            if (!in.next_content(content, raw)) {
                in.fail(std::string("truncated: the ") + section + " section ends after " + std::to_string(k) + " of " +
                        std::to_string(atom_count) + " lines");
            }
            if (detail::is_section_keyword(content)) in.fail(count_mismatch(section, k));
            parse_line(detail::line_reader::split(content));
        }
        // More lines than the header's count: say so, not "unsupported section" at the first extra line.
        if (!in.next_content(content, raw)) return;
        if (detail::is_section_keyword(content)) {
            in.unread();
            return;
        }
        const std::size_t first_extra = in.line_number();
        long long lines = atom_count + 1;
        while (in.next_content(content, raw) && !detail::is_section_keyword(content)) ++lines;
        in.fail_at(first_extra, count_mismatch(section, lines));
    };
    while (in.next_content(content, raw)) {
        const auto w = detail::line_reader::split(content);
        if (w[0] == "Atoms") {
            if (have_atoms) in.fail("second Atoms section");
            // The style comment is optional in LAMMPS; when present it must say sphere.
            const std::string_view comment = raw.find('#') == std::string_view::npos
                                                 ? std::string_view()
                                                 : detail::line_reader::trim(raw.substr(raw.find('#') + 1));
            if (!comment.empty() && detail::line_reader::split(comment).front() != "sphere") {
                in.fail("the Atoms section is for atom_style '" + std::string(detail::line_reader::split(comment).front()) +
                        "', expected 'sphere'");
            }
            have_atoms = true;
            data.atoms.reserve(static_cast<std::size_t>(atom_count));
            read_section_lines("Atoms", [&](const std::vector<std::string_view>& f) {
                if (f.size() != 7 && f.size() != 10) {
                    in.fail("an atom_style sphere Atoms line has 7 or 10 columns (id type diameter density x y z "
                            "[ix iy iz]), got " + std::to_string(f.size()));
                }
                lammps_atom a{};
                a.line = in.line_number();
                a.id = in.integer<std::uint32_t>(f[0], "atom id");
                if (a.id == 0) in.fail("atom id 0 (LAMMPS ids start at 1)");
                a.type = in.integer<int>(f[1], "atom type");
                if (a.type < 1 || a.type > data.atom_types) {
                    in.fail("atom type " + std::to_string(a.type) + " outside 1.." + std::to_string(data.atom_types));
                }
                a.diameter = in.real(f[2], "diameter");
                if (!(a.diameter > 0.0)) in.fail("diameter must be positive");
                a.density = in.real(f[3], "density");
                if (!(a.density > 0.0)) in.fail("density must be positive");
                {  // LAMMPS derives the mass and inertia (sphere convention): they must be usable numbers
                    const double r = 0.5 * a.diameter, m = detail::sphere_mass(r, a.density);
                    const double inertia = body_model{}.inertia(m, r);
                    if (!(r > 0.0 && m > 0.0 && std::isfinite(m) && inertia > 0.0 && std::isfinite(inertia) &&
                          std::isfinite(1.0 / m) && std::isfinite(1.0 / inertia))) {
                        in.fail("diameter " + format_number(a.diameter) + " and density " + format_number(a.density) +
                                " give a mass " + format_number(m) + " and inertia " + format_number(inertia) +
                                " that are not positive finite numbers");
                    }
                }
                for (int c = 0; c < 3; ++c) a.position[c] = in.real(f[4 + c], "coordinate");
                if (!detail::inside_box(data, a.position)) in.fail("atom " + std::to_string(a.id) + " lies outside the box");
                if (f.size() == 10) {
                    for (int c = 0; c < 3; ++c) a.image[c] = in.integer<int>(f[7 + c], "image flag");
                }
                if (!index_of_id.emplace(a.id, data.atoms.size()).second) in.fail("duplicate atom id " + std::to_string(a.id));
                data.atoms.push_back(a);
            });
        } else if (w[0] == "Velocities") {
            if (!have_atoms) in.fail("the Velocities section comes before the Atoms section");
            if (have_velocities) in.fail("second Velocities section");
            have_velocities = true;
            std::vector<bool> seen(data.atoms.size(), false);
            read_section_lines("Velocities", [&](const std::vector<std::string_view>& f) {
                if (f.size() != 7) {
                    in.fail("an atom_style sphere Velocities line has 7 columns (id vx vy vz wx wy wz), got " +
                            std::to_string(f.size()));
                }
                const auto id = in.integer<std::uint32_t>(f[0], "atom id");
                const auto it = index_of_id.find(id);
                if (it == index_of_id.end()) in.fail("velocity for unknown atom id " + std::to_string(id));
                if (seen[it->second]) in.fail("second velocity for atom id " + std::to_string(id));
                seen[it->second] = true;
                auto& a = data.atoms[it->second];
                for (int c = 0; c < 3; ++c) a.velocity[c] = in.real(f[1 + c], "velocity");
                for (int c = 0; c < 3; ++c) a.angular_velocity[c] = in.real(f[4 + c], "angular velocity");
            });
        } else {
            in.fail("unsupported section '" + std::string(w[0]) + "' (expected Atoms or Velocities of atom_style sphere)");
        }
    }
    if (!have_atoms && atom_count > 0) in.fail_file("truncated: no Atoms section");
    return data;
}

/// Converts particles to a data file: atom id = particle id + 1, type = type_of_material[material]
/// (type_of_material[m] is the LAMMPS type of material index m; talus beds use 1 = bed disc,
/// 2 = intruder). 2D vectors get z = 0 and the angular velocity becomes (0, 0, w). The density
/// written is the one for which LAMMPS's (and talus's) m = 4/3 pi r^3 rho gives back exactly the
/// particle's mass; the inertia is not stored (LAMMPS and append_particles use 2/5 m r^2), nor the
/// integrated angle.
template <class Space>
lammps_data to_lammps_data(const particle_set<Space>& p, std::array<double, 3> lower, std::array<double, 3> upper,
                           const std::vector<int>& type_of_material) {
    lammps_data data;
    data.lower = lower;
    data.upper = upper;
    data.atom_types = 0;
    for (int t : type_of_material) {
        if (t < 1) throw invalid_parameter("type_of_material", "LAMMPS atom types start at 1, got " + std::to_string(t));
        data.atom_types = std::max(data.atom_types, t);
    }
    data.atom_types = std::max(data.atom_types, 1);
    data.atoms.reserve(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.material[i] >= type_of_material.size()) {
            throw invalid_parameter("type_of_material", "has no LAMMPS type for material " + std::to_string(p.material[i]) +
                                                            " of particle " + std::to_string(i));
        }
        if (p.id[i] == std::numeric_limits<std::uint32_t>::max()) {
            throw invalid_parameter("particle id", "too large for a LAMMPS atom id");
        }
        lammps_atom a{};
        a.id = p.id[i] + 1;
        a.type = type_of_material[p.material[i]];
        a.diameter = 2.0 * p.radius[i];
        a.density = detail::density_for_mass(p.radius[i], p.mass[i]);
        if constexpr (Space::dim == 2) {
            a.position = Eigen::Vector3d(p.position[i].x(), p.position[i].y(), 0.0);
            a.velocity = Eigen::Vector3d(p.velocity[i].x(), p.velocity[i].y(), 0.0);
            a.angular_velocity = Eigen::Vector3d(0.0, 0.0, p.angular_velocity[i]);
        } else {
            a.position = p.position[i];
            a.velocity = p.velocity[i];
            a.angular_velocity = p.angular_velocity[i];
        }
        data.atoms.push_back(a);
    }
    return data;
}

/// Appends the atoms of `data` to `p` in order of atom id: particle id = atom id - 1, material =
/// material_of_type[type - 1] (material_of_type[0] is the material of type 1), radius = diameter/2,
/// mass = 4/3 pi r^3 density, inertia = 2/5 m r^2 (body::sphere), velocity and angular velocity
/// from the Velocities section (in 2D: x, y and the z spin; a nonzero z, vz, wx or wy is refused).
template <class Space>
void append_particles(const lammps_data& data, particle_set<Space>& p, const std::vector<std::uint16_t>& material_of_type) {
    std::vector<const lammps_atom*> atoms;
    atoms.reserve(data.atoms.size());
    for (const auto& a : data.atoms) atoms.push_back(&a);
    std::sort(atoms.begin(), atoms.end(), [](const lammps_atom* a, const lammps_atom* b) { return a->id < b->id; });
    // Validate everything first so a refused file leaves `p` unchanged.
    for (const lammps_atom* a : atoms) {
        const std::string atom = "atom " + std::to_string(a->id);
        if (a->id == 0) throw invalid_parameter("atom id", "LAMMPS atom ids start at 1, got 0");
        if (a->type < 1 || static_cast<std::size_t>(a->type) > material_of_type.size()) {
            throw invalid_parameter("material_of_type", "has no material for LAMMPS type " + std::to_string(a->type) + " of " + atom);
        }
        if constexpr (Space::dim == 2) {
            if (a->position.z() != 0.0 || a->velocity.z() != 0.0 || a->angular_velocity.x() != 0.0 ||
                a->angular_velocity.y() != 0.0) {
                throw invalid_parameter(atom, "has out-of-plane position, velocity or spin in a 2D simulation");
            }
        }
        require_positive(atom + " diameter", a->diameter);
        require_positive(atom + " density", a->density);
    }
    for (std::size_t k = 1; k < atoms.size(); ++k) {
        if (atoms[k]->id == atoms[k - 1]->id) throw invalid_parameter("atom id", "duplicate id " + std::to_string(atoms[k]->id));
    }
    p.reserve(p.size() + atoms.size());
    const body_model sphere{};
    for (const lammps_atom* a : atoms) {
        const double radius = 0.5 * a->diameter;
        const double mass = sphere.mass(radius, a->density);
        typename Space::vector x, v;
        if constexpr (Space::dim == 2) {
            x = typename Space::vector(a->position.x(), a->position.y());
            v = typename Space::vector(a->velocity.x(), a->velocity.y());
        } else {
            x = a->position;
            v = a->velocity;
        }
        const std::size_t i = p.add(x, radius, mass, sphere.inertia(mass, radius), material_of_type[a->type - 1], v);
        if constexpr (Space::dim == 2) {
            p.angular_velocity[i] = a->angular_velocity.z();
        } else {
            p.angular_velocity[i] = a->angular_velocity;
        }
        p.id[i] = a->id - 1;
    }
}

}  // namespace talus::io
