#pragma once
// Reading LAMMPS data files (atom_style sphere; the layout: lammps_data_format.hpp), strictly: every
// problem is reported with its file and line.

#include <talus/core/error.hpp>
#include <talus/core/format_number.hpp>
#include <talus/core/hash.hpp>
#include <talus/io/lammps_data_format.hpp>
#include <talus/io/number_format.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace talus::io {

namespace detail {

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
        const auto is_space = [](char c) {
            return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
        };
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
    static constexpr std::string_view sections[] = {"Atoms",
                                                    "Velocities",
                                                    "Masses",
                                                    "Ellipsoids",
                                                    "Lines",
                                                    "Triangles",
                                                    "Bodies",
                                                    "Bonds",
                                                    "Angles",
                                                    "Dihedrals",
                                                    "Impropers",
                                                    "Pair",
                                                    "PairIJ",
                                                    "Bond",
                                                    "Angle",
                                                    "Dihedral",
                                                    "Improper",
                                                    "BondBond",
                                                    "BondAngle",
                                                    "MiddleBondTorsion",
                                                    "EndBondTorsion",
                                                    "AngleTorsion",
                                                    "AngleAngleTorsion",
                                                    "BondBond13",
                                                    "AngleAngle"};
    return std::find(std::begin(sections), std::end(sections), words.front()) != std::end(sections);
}

}  // namespace detail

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
    if (text.find('\0') != std::string::npos)
        throw invalid_parameter(path.string(), "binary data, not a LAMMPS data file");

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
            in.fail_file(
                "checksum mismatch: the file is corrupted or was edited (for deliberate edits delete both "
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
            if (atom_count < 0 || atom_count > std::numeric_limits<std::uint32_t>::max())
                in.fail("atom count out of range");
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
                in.fail("the Atoms section is for atom_style '" +
                        std::string(detail::line_reader::split(comment).front()) + "', expected 'sphere'");
            }
            have_atoms = true;
            data.atoms.reserve(static_cast<std::size_t>(atom_count));
            read_section_lines("Atoms", [&](const std::vector<std::string_view>& f) {
                if (f.size() != 7 && f.size() != 10) {
                    in.fail(
                        "an atom_style sphere Atoms line has 7 or 10 columns (id type diameter density x y z "
                        "[ix iy iz]), got " +
                        std::to_string(f.size()));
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
                if (!detail::inside_box(data, a.position))
                    in.fail("atom " + std::to_string(a.id) + " lies outside the box");
                if (f.size() == 10) {
                    for (int c = 0; c < 3; ++c) a.image[c] = in.integer<int>(f[7 + c], "image flag");
                }
                if (!index_of_id.emplace(a.id, data.atoms.size()).second)
                    in.fail("duplicate atom id " + std::to_string(a.id));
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
            in.fail("unsupported section '" + std::string(w[0]) +
                    "' (expected Atoms or Velocities of atom_style sphere)");
        }
    }
    if (!have_atoms && atom_count > 0) in.fail_file("truncated: no Atoms section");
    return data;
}

}  // namespace talus::io
