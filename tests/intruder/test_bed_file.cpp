// Bed files: what load_bed and read_lammps_data refuse, and how the refusal reads.
#include "intruder_include.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace talus;
namespace fs = std::filesystem;

namespace {

const fs::path source_dir = TALUS_SOURCE_DIR;
const fs::path tiny_bed = source_dir / "tests/programs/phase_diagram/tiny_bed.data";

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(TALUS_BINARY_DIR) / "test_bed_file_scratch" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const fs::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
}

/// The tiny bed's text without the two "# talus" lines (an edited file), each line through `edit`.
template <class Edit>
std::string edited_tiny_bed(Edit edit) {
    std::istringstream in(slurp(tiny_bed));
    std::string out, line;
    while (std::getline(in, line))
        if (line.rfind("# talus", 0) != 0) out += edit(line) + "\n";
    return out;
}

/// The message load_bed refuses `file` with ("" when it loads).
std::string load_refusal(const fs::path& file) {
    try {
        (void)intruder::load_bed(file);
        return "";
    } catch (const invalid_parameter& e) {
        return e.what();
    }
}

/// The 1-based line of `text` that starts with `prefix`.
std::size_t line_of(const std::string& text, const std::string& prefix) {
    std::istringstream in(text);
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n)
        if (line.rfind(prefix, 0) == 0) return n;
    return 0;
}

}  // namespace

TEST_CASE("load_bed refuses coincident or overlapping discs naming the file and both atoms") {
    const auto dir = scratch("overlap");
    const auto source = io::read_lammps_data(tiny_bed);
    REQUIRE(source.atoms[0].id == 1);
    REQUIRE(source.atoms[1].id == 2);
    const double r1 = 0.5 * source.atoms[0].diameter, r2 = 0.5 * source.atoms[1].diameter;
    // Atom 2 placed beside atom 1 (same y) overlapping it by `fraction` of the smaller radius.
    const auto with_overlap = [&](const std::string& name, double fraction) {
        auto data = source;
        data.atoms[1].position = data.atoms[0].position;
        data.atoms[1].position.x() += r1 + r2 - fraction * std::min(r1, r2);
        const fs::path f = dir / name;
        io::write_lammps_data(f, data);
        return f;
    };
    {
        auto data = source;
        data.atoms[1].position = data.atoms[0].position;
        const fs::path f = dir / "coincident.data";
        io::write_lammps_data(f, data);
        const std::string what = load_refusal(f);
        INFO(what);
        CHECK(what.rfind(f.string() + ": atoms 1 and 2 have the same centre: not a settled bed", 0) == 0);
        CHECK(what.find('\n') == std::string::npos);
    }
    {
        const fs::path f = with_overlap("overlap60.data", 0.6);
        const std::string what = load_refusal(f);
        INFO(what);
        CHECK(what.rfind(f.string() +
                             ": atoms 1 and 2 overlap by 60 % of the smaller radius: not a settled bed (1 pair "
                             "overlaps by more than the 50 % a run allows)",
                         0) == 0);
    }
    // Below the bound a bed loads: deep soft beds are squeezed that much (see max_bed_overlap).
    CHECK(load_refusal(with_overlap("overlap40.data", 0.4)) == "");
}

TEST_CASE("the committed settled beds load, their overlaps far below the bound") {
    for (const std::string name : {"tests/programs/phase_diagram/tiny_bed.data", "docs/figures/science/bed600.data"}) {
        INFO(name);
        const auto b = intruder::load_bed(source_dir / name);
        const auto o = intruder::disc_overlaps(b.particles, intruder::max_bed_overlap);
        CHECK(o.above == 0);
        CHECK(o.worst < 0.1);
    }
}

TEST_CASE("disc_overlaps finds the pairs and the worst overlap that comparing all pairs finds") {
    const auto brute = [](const particle_set<space2>& p, double threshold) {
        intruder::overlap_summary s;
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::size_t j = i + 1; j < p.size(); ++j) {
                const double reach = p.radius[i] + p.radius[j], d = (p.position[i] - p.position[j]).norm();
                if (!(d < reach)) continue;
                const double relative = (reach - d) / std::min(p.radius[i], p.radius[j]);
                if (relative > threshold) ++s.above;
                if (relative > s.worst) s.worst = relative, s.first = i, s.second = j;
            }
        return s;
    };
    const auto compare = [&](const particle_set<space2>& p) {
        for (double threshold : {0.0, 0.01, 0.5}) {
            const auto grid = intruder::disc_overlaps(p, threshold), all = brute(p, threshold);
            CHECK(grid.above == all.above);
            CHECK(grid.worst == all.worst);
            CHECK(grid.first == all.first);
            CHECK(grid.second == all.second);
        }
    };
    const auto bed600 = intruder::load_bed(source_dir / "docs/figures/science/bed600.data");
    compare(bed600.particles);
    // A random cloud with a few discs far larger than the median (compared with every disc).
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    particle_set<space2> cloud;
    for (int k = 0; k < 1500; ++k) {
        const double r = k % 300 == 0 ? 0.3 : 0.005 + 0.01 * u(rng);
        cloud.add(space2::vector(u(rng), 3.0 * u(rng)), r, 1.0, 1.0, 0);
    }
    compare(cloud);
    CHECK(intruder::disc_overlaps(cloud, 0.0).above > 100);
}

TEST_CASE("a header atom count that disagrees with the Atoms section is named as such") {
    const auto dir = scratch("count");
    for (const auto& [count, lines] : {std::pair{150, 151}, std::pair{152, 151}}) {
        const std::string text = edited_tiny_bed([count = count](const std::string& line) {
            return line == "151 atoms" ? std::to_string(count) + " atoms" : line;
        });
        const fs::path f = dir / ("count" + std::to_string(count) + ".data");
        spit(f, text);
        const std::string what = load_refusal(f);
        INFO(what);
        CHECK(what.rfind(f.string() + ":", 0) == 0);
        CHECK(what.find(": the header says " + std::to_string(count) + " atoms, the Atoms section has " +
                        std::to_string(lines) + " lines") != std::string::npos);
    }
}

TEST_CASE("every refusal of a bed file names the file, and the line when one line is at fault") {
    const auto dir = scratch("named");
    // Atom 5's diameter or its z replaced.
    const auto atom5 = [](int column, const std::string& value) {
        return [=](const std::string& line) {
            if (line.rfind("5 1 ", 0) != 0 || std::count(line.begin(), line.end(), ' ') != 9) return line;
            std::istringstream in(line);
            std::vector<std::string> w(10);
            for (auto& x : w) in >> x;
            w[column] = value;
            std::string out;
            for (const auto& x : w) out += (out.empty() ? "" : " ") + x;
            return out;
        };
    };
    struct refusal {
        const char* name;
        std::string text;
        const char* expected;
    };
    const std::vector<refusal> cases{
        {"huge.data", edited_tiny_bed(atom5(2, "1e300")), "diameter 1e+300 and density 2500 give a mass inf"},
        {"tiny.data", edited_tiny_bed(atom5(2, "1e-320")), "diameter 1e-320 and density 2500 give a mass 0"},
        {"wide.data", edited_tiny_bed(atom5(2, "1")), "atom 5 overlaps a wall or the floor"},
        {"raised.data", edited_tiny_bed(atom5(6, "0.001")), "atom 5 has a z, vz, wx or wy that is not 0"},
    };
    for (const auto& c : cases) {
        const fs::path f = dir / c.name;
        spit(f, c.text);
        const std::size_t line = line_of(c.text, "5 1 ");
        REQUIRE(line > 0);
        const std::string what = load_refusal(f);
        INFO(std::string(c.name) << ": " << what);
        CHECK(what.rfind(f.string() + ":" + std::to_string(line) + ": ", 0) == 0);
        CHECK(what.find(c.expected) != std::string::npos);
    }
}
