// talus::io: atomic writes, LAMMPS data files, CSV, VTK and LAMMPS dumps.
#include "scratch.hpp"
#include "talus_include.hpp"  // talus.hpp includes talus/io/*

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>

using namespace talus;
namespace fs = std::filesystem;

namespace {

/// This file's scratch directories, under TALUS_BINARY_DIR/test_io_scratch.
struct scratch_dir : talus_test::scratch_dir {
    explicit scratch_dir(const std::string& name) : talus_test::scratch_dir("test_io_scratch", name) {}
};
using talus_test::slurp;
using talus_test::spit;

/// A small 2D polydisperse bed with an intruder (material 1), random velocities and spins.
particle_set<space2> sample_bed(std::size_t n, unsigned seed = 7) {
    particle_set<space2> p;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const body_model sphere{};
    const double d = 0.005;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = 0.5 * d * (0.8 + 0.4 * unit(rng));
        const Eigen::Vector2d x(0.01 + 0.3 * unit(rng), 0.01 + 0.2 * unit(rng));
        const std::size_t k =
            p.add(x, r, 2500.0, 0, sphere, Eigen::Vector2d(unit(rng) - 0.5, 1e-7 * (unit(rng) - 0.5)));
        p.angular_velocity[k] = 10.0 * (unit(rng) - 0.5);
    }
    const std::size_t k = p.add(Eigen::Vector2d(0.15, 0.1), 3.0 * d, 1180.0, 1, sphere);
    p.angular_velocity[k] = -0.3;
    return p;
}

const std::array<double, 3> box_lower{0.0, 0.0, -0.0025};
const std::array<double, 3> box_upper{0.32, 0.25, 0.0025};

/// Forces and torques so that the dump and VTK columns carry something to check.
void add_forces(particle_set<space2>& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.force[i] = Eigen::Vector2d(1e-3 * double(i), -2.5e-2 / (1.0 + double(i)));
        p.torque[i] = 1e-7 * double(i % 7) - 3e-7;
    }
}

/// The LAMMPS executable, or empty when it is not installed. TALUS_LMP overrides the search
/// (a path, or "none" to exercise the skip).
std::string find_lmp() {
    if (const char* forced = std::getenv("TALUS_LMP")) return std::string(forced) == "none" ? std::string() : forced;
    if (fs::exists("/usr/bin/lmp")) return "/usr/bin/lmp";
    return std::system("command -v lmp > /dev/null 2>&1") == 0 ? std::string("lmp") : std::string();
}

/// Runs LAMMPS on `input` inside `dir`; returns its exit status (output in dir/lmp.out).
int run_lmp(const std::string& lmp, const fs::path& dir, const std::string& input) {
    spit(dir / "in.lmp", input);
    const std::string command = "cd '" + dir.string() +
                                "' && OMPI_MCA_plm=isolated OMPI_MCA_btl_vader_single_copy_mechanism=none " + lmp +
                                " -in in.lmp -log none -screen lmp.out > /dev/null 2>&1";
    return std::system(command.c_str());
}

/// Rows of a single-frame LAMMPS text dump: column name -> values, in file order.
std::map<std::string, std::vector<double>> read_dump_columns(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::map<std::string, std::vector<double>> columns;
    std::vector<std::string> names;
    while (std::getline(in, line)) {
        if (line.rfind("ITEM: ATOMS", 0) == 0) {
            std::istringstream words(line.substr(11));
            for (std::string w; words >> w;) names.push_back(w);
            break;
        }
    }
    while (std::getline(in, line) && line.rfind("ITEM:", 0) != 0) {
        std::istringstream words(line);
        for (const auto& name : names) {
            double v;
            words >> v;
            columns[name].push_back(v);
        }
    }
    return columns;
}

/// Values of the DataArray named `name` in an ASCII .vtp file (a minimal XML reader for tests).
std::vector<double> vtp_array(const std::string& xml, const std::string& name) {
    const std::size_t at = xml.find("Name=\"" + name + "\"");
    REQUIRE(at != std::string::npos);
    const std::size_t start = xml.find('>', at) + 1, stop = xml.find("</DataArray>", start);
    std::istringstream words(xml.substr(start, stop - start));
    std::vector<double> values;
    for (double v; words >> v;) values.push_back(v);
    return values;
}

}  // namespace

TEST_CASE("fnv1a64: the published FNV-1a 64-bit test vectors, and pieces hash as their concatenation") {
    CHECK(fnv1a64("") == 0xcbf29ce484222325ull);
    CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cull);
    CHECK(fnv1a64("foobar") == 0x85944171f73967e8ull);
    CHECK(fnv1a64("bar", fnv1a64("foo")) == fnv1a64("foobar"));
    CHECK(hex16(0x85944171f73967e8ull) == "85944171f73967e8");
    CHECK(hex16(10) == "000000000000000a");
}

TEST_CASE("write_atomically replaces the file and leaves no temporary behind") {
    scratch_dir dir("atomic_replace");
    const fs::path target = dir.path / "out.txt";
    io::write_file_atomically(target, "first\n");
    CHECK(slurp(target) == "first\n");
    io::write_atomically(target, [](std::ostream& out) { out << "second " << 42 << '\n'; });
    CHECK(slurp(target) == "second 42\n");
    CHECK(dir.entries() == std::vector<std::string>{"out.txt"});
}

TEST_CASE("write_atomically keeps the old file when the writer throws") {
    scratch_dir dir("atomic_throw");
    const fs::path target = dir.path / "state.txt";
    io::write_file_atomically(target, "good old contents\n");
    CHECK_THROWS_WITH_AS(io::write_atomically(target,
                                              [](std::ostream& out) {
                                                  out << std::string(200000,
                                                                     'x');  // past the buffer: bytes hit the temp file
                                                  throw std::logic_error("writer gave up");
                                              }),
                         "writer gave up", std::logic_error);
    CHECK(slurp(target) == "good old contents\n");
    CHECK(dir.entries() == std::vector<std::string>{"state.txt"});
}

TEST_CASE("write_atomically reports an unwritable place as '<path>: <reason>'") {
    scratch_dir dir("atomic_fail");
    const fs::path target = dir.path / "no_such_dir" / "out.txt";
    try {
        io::write_file_atomically(target, "x");
        FAIL("expected std::runtime_error");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CHECK(what.find(target.string() + ": ") == 0);
        CHECK(what.find("No such file or directory") != std::string::npos);
    }
    // Renaming over a directory fails after the data was written: the temporary must go.
    fs::create_directories(dir.path / "occupied");
    fs::create_directories(dir.path / "occupied" / "child");
    CHECK_THROWS_AS(io::write_file_atomically(dir.path / "occupied", "x"), std::runtime_error);
    CHECK(dir.entries() == std::vector<std::string>{"occupied"});
}

TEST_CASE("atomic_output_file: nothing appears until commit, discard leaves the target alone") {
    scratch_dir dir("atomic_stream");
    const fs::path target = dir.path / "series.csv";
    {
        io::atomic_output_file f(target);
        f.stream() << "a,b\n";
        f.flush();
        CHECK_FALSE(fs::exists(target));
        CHECK(fs::exists(f.temporary_path()));
    }  // destroyed uncommitted
    CHECK(dir.entries().empty());
    io::atomic_output_file f(target);
    f.stream() << "a,b\n1,2\n";
    f.commit();
    CHECK(slurp(target) == "a,b\n1,2\n");
    CHECK(dir.entries() == std::vector<std::string>{"series.csv"});
    CHECK_THROWS_AS(f.commit(), std::runtime_error);

    // Move-assigning over an open output abandons it like its destructor would.
    io::atomic_output_file g(dir.path / "one.txt");
    g.stream() << "never";
    g = io::atomic_output_file(dir.path / "two.txt");
    g.stream() << "two";
    g.commit();
    CHECK(dir.entries() == std::vector<std::string>{"series.csv", "two.txt"});
}

TEST_CASE("remove_stale_temporaries removes what killed writers left, nothing else") {
    scratch_dir dir("atomic_stale");
    const fs::path target = dir.path / "bed.data";
    spit(dir.path / ".bed.data.tmp-999999999-0", "left by a dead process");  // no such pid
    io::atomic_output_file live(target);                                     // ours: alive
    spit(dir.path / "bed.data.partial", "resumable");
    spit(dir.path / ".other.tmp-999999999-0", "another target");
    CHECK(io::remove_stale_temporaries(target) == 1);
    CHECK_FALSE(fs::exists(dir.path / ".bed.data.tmp-999999999-0"));
    CHECK(fs::exists(live.temporary_path()));
    CHECK(fs::exists(dir.path / "bed.data.partial"));
    CHECK(fs::exists(dir.path / ".other.tmp-999999999-0"));
    CHECK(dir.entries().size() == 3);
}

TEST_CASE("LAMMPS data: write then read is bit-identical") {
    scratch_dir dir("lammps_roundtrip");
    const auto p = sample_bed(300);
    const auto data = io::to_lammps_data(p, box_lower, box_upper, {io::lammps_type_bed, io::lammps_type_intruder});
    REQUIRE(data.atoms.size() == 301);
    CHECK(data.atoms.back().type == 2);
    CHECK(data.atoms.front().id == 1);
    CHECK(data.atoms.front().density == 2500.0);  // a mass made from rho writes rho back exactly
    CHECK(data.atoms.back().density == 1180.0);
    const fs::path file = dir.path / "bed.data";
    io::write_lammps_data(file, data);
    CHECK(dir.entries() == std::vector<std::string>{"bed.data"});

    const auto back = io::read_lammps_data(file);
    CHECK(back.lower == box_lower);
    CHECK(back.upper == box_upper);
    CHECK(back.atom_types == 2);
    REQUIRE(back.atoms.size() == data.atoms.size());
    for (std::size_t i = 0; i < data.atoms.size(); ++i) {
        const auto &a = data.atoms[i], &b = back.atoms[i];
        CHECK(a.id == b.id);
        CHECK(a.type == b.type);
        CHECK(a.diameter == b.diameter);  // exact: == on doubles
        CHECK(a.density == b.density);
        CHECK(a.position == b.position);
        CHECK(a.velocity == b.velocity);
        CHECK(a.angular_velocity == b.angular_velocity);
    }

    // Into particles again: same radius, mass, inertia, velocities, ids, materials, bit for bit.
    particle_set<space2> q;
    io::append_particles(back, q, {0, 1});
    REQUIRE(q.size() == p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(q.position[i] == p.position[i]);
        CHECK(q.velocity[i] == p.velocity[i]);
        CHECK(q.angular_velocity[i] == p.angular_velocity[i]);
        CHECK(q.radius[i] == p.radius[i]);
        CHECK(q.mass[i] == p.mass[i]);
        CHECK(q.inverse_inertia[i] == p.inverse_inertia[i]);
        CHECK(q.material[i] == p.material[i]);
        CHECK(q.id[i] == p.id[i]);
    }
}

TEST_CASE("LAMMPS data: a mass not made from a round density still round-trips exactly") {
    particle_set<space2> p;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(0.5, 2.0);
    int exact = 0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
        const double r = 1e-3 * unit(rng), m = 1e-5 * unit(rng);
        const double rho = io::detail::density_for_mass(r, m);
        exact += body_model{}.mass(r, rho) == m;
        CHECK(std::abs(body_model{}.mass(r, rho) - m) <= 2.3e-16 * m);  // at worst the neighbouring double
    }
    MESSAGE(exact << " of " << n << " arbitrary masses reproduced bit for bit");
    CHECK(exact >= n * 9 / 10);
}

TEST_CASE("LAMMPS data: atoms are appended in id order with the documented type->material map") {
    io::lammps_data d;
    d.lower = {0, 0, -1};
    d.upper = {10, 10, 1};
    d.atoms.push_back({.id = 5, .type = 2, .diameter = 2.0, .density = 3.0, .position = {5, 5, 0}});
    d.atoms.push_back({.id = 2, .type = 1, .diameter = 1.0, .density = 3.0, .position = {1, 1, 0}});
    particle_set<space2> p;
    io::append_particles(d, p, {7, 9});
    REQUIRE(p.size() == 2);
    CHECK(p.id[0] == 1);
    CHECK(p.id[1] == 4);
    CHECK(p.material[0] == 7);
    CHECK(p.material[1] == 9);
    CHECK(p.radius[1] == 1.0);
    CHECK(p.mass[1] == doctest::Approx(4.0 / 3.0 * std::numbers::pi * 3.0).epsilon(1e-15));
    CHECK(1.0 / p.inverse_inertia[1] == doctest::Approx(0.4 * p.mass[1]).epsilon(1e-15));
    CHECK_THROWS_AS(io::append_particles(d, p, {7}), invalid_parameter);  // no material for type 2
    CHECK(p.size() == 2);                                                 // refused before touching p
    d.atoms[0].position.z() = 0.5;
    CHECK_THROWS_AS(io::append_particles(d, p, {7, 9}), invalid_parameter);
}

TEST_CASE("LAMMPS data: corrupt, truncated and foreign files are refused naming the problem") {
    scratch_dir dir("lammps_refuse");
    const auto p = sample_bed(20);
    const fs::path good = dir.path / "good.data";
    io::write_lammps_data(good, io::to_lammps_data(p, box_lower, box_upper, {1, 2}));
    const std::string text = slurp(good);

    const auto refused = [&](const std::string& name, const std::string& contents, const std::string& expected) {
        const fs::path f = dir.path / name;
        spit(f, contents);
        try {
            (void)io::read_lammps_data(f);
            FAIL_CHECK(name << ": accepted");
        } catch (const invalid_parameter& e) {
            const std::string what = e.what();
            INFO(name << ": " << what);
            CHECK(what.find(f.string()) == 0);
            CHECK(what.find(expected) != std::string::npos);
        }
    };
    SUBCASE("truncated") {
        refused("cut.data", text.substr(0, text.size() / 2), "truncated");
        refused("cut_end.data", text.substr(0, text.size() - 5), "checksum");
    }
    SUBCASE("a flipped digit") {
        std::string bad = text;
        const std::size_t at = bad.find("Atoms # sphere") + 30;
        bad[at] = bad[at] == '1' ? '2' : '1';
        refused("flipped.data", bad, "checksum mismatch");
    }
    SUBCASE("empty and binary") {
        refused("empty.data", "", "empty file");
        refused("binary.data",
                std::string("\x7f"
                            "ELF\0\1\2",
                            7),
                "binary");
    }
    SUBCASE("foreign text") {
        refused("notes.data", "hello\nthis is not a data file\n", "unexpected header line");
        refused(
            "atomic.data",
            "title\n\n2 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # atomic\n\n1 1 0.5 0.5 0\n2 1 0.2 0.2 0\n",
            "atom_style 'atomic'");
        refused("masses.data",
                "title\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nMasses\n\n1 1.0\n",
                "unsupported section 'Masses'");
    }
    SUBCASE("structural errors in a file without the talus checksum") {
        const std::string head =
            "title\n\n2 atoms\n2 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # sphere\n\n";
        refused("short.data", head + "1 1 0.1 1000 0.5 0.5 0\n", "truncated: the Atoms section ends after 1 of 2");
        refused("columns.data", head + "1 1 0.1 1000 0.5 0.5\n2 1 0.1 1000 0.5 0.5 0\n", "7 or 10 columns");
        refused("number.data", head + "1 1 0.1 1o00 0.5 0.5 0\n2 1 0.1 1000 0.5 0.5 0\n", "bad density '1o00'");
        refused("type.data", head + "1 3 0.1 1000 0.5 0.5 0\n2 1 0.1 1000 0.5 0.5 0\n", "atom type 3 outside 1..2");
        refused("dup.data", head + "1 1 0.1 1000 0.5 0.5 0\n1 1 0.1 1000 0.2 0.5 0\n", "duplicate atom id 1");
        refused("outside.data", head + "1 1 0.1 1000 1.5 0.5 0\n2 1 0.1 1000 0.2 0.5 0\n", "outside the box");
        refused("nan.data", head + "1 1 nan 1000 0.5 0.5 0\n2 1 0.1 1000 0.2 0.5 0\n", "diameter is not finite");
        refused("vel.data", head + "1 1 0.1 1000 0.5 0.5 0\n2 1 0.1 1000 0.2 0.5 0\n\nVelocities\n\n1 0 0 0 0 0 0\n",
                "truncated: the Velocities section ends after 1 of 2");
        refused("noatoms.data", "title\n\n2 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n", "no 'N atoms' line");
    }
    SUBCASE("the line number is named") {
        const std::string head =
            "title\n\n2 atoms\n2 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n-1 1 zlo zhi\n\nAtoms # sphere\n\n";
        refused("line.data", head + "1 1 0.1 1000 0.5 0.5 0\n2 1 0.1 -4 0.2 0.5 0\n",
                "line.data:12: density must be positive");
    }
}

TEST_CASE("LAMMPS data: a file without the talus lines (as LAMMPS writes them) is read") {
    scratch_dir dir("lammps_plain");
    const fs::path f = dir.path / "plain.data";
    spit(
        f,
        "LAMMPS data file via write_data, version 7 Jan 2022, timestep = 0\n\n2 atoms\n2 atom types\n\n"
        "0 1 xlo xhi\n0 1 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"
        "2 2 0.1 2000 0.7 0.7 0 0 0 0\n1 1 0.2 1000 0.3 0.3 0 0 0 0\n\nVelocities\n\n1 1.5 0 0 0 0 2\n2 0 0 0 0 0 0\n");
    const auto d = io::read_lammps_data(f);
    REQUIRE(d.atoms.size() == 2);
    CHECK(d.atoms[1].id == 1);
    CHECK(d.atoms[1].velocity.x() == 1.5);
    CHECK(d.atoms[1].angular_velocity.z() == 2.0);
    CHECK(d.upper[2] == 0.5);
}

TEST_CASE("write_lammps_data refuses what LAMMPS would refuse and leaves the old file") {
    scratch_dir dir("lammps_write_refuse");
    const fs::path f = dir.path / "bed.data";
    io::write_file_atomically(f, "old\n");
    auto d = io::to_lammps_data(sample_bed(5), box_lower, box_upper, {1, 2});
    d.atoms[2].position.x() = 1.0;  // outside the box
    CHECK_THROWS_AS(io::write_lammps_data(f, d), invalid_parameter);
    d.atoms[2].position.x() = 0.1;
    d.atoms[3].id = d.atoms[4].id;
    CHECK_THROWS_AS(io::write_lammps_data(f, d), invalid_parameter);
    d = io::to_lammps_data(sample_bed(5), box_lower, box_upper, {1, 2});
    d.atoms[1].type = 3;  // the file declares 2 atom types
    const std::string bad_type = ": atom " + std::to_string(d.atoms[1].id) + " type: must lie in 1..2, got 3";
    CHECK_THROWS_WITH_AS(io::write_lammps_data(f, d), doctest::Contains(bad_type.c_str()), invalid_parameter);
    CHECK(slurp(f) == "old\n");
    CHECK(dir.entries() == std::vector<std::string>{"bed.data"});
    CHECK_THROWS_AS(io::to_lammps_data(sample_bed(5), box_lower, box_upper, {1}),
                    invalid_parameter);  // no type for material 1
}

TEST_CASE("LAMMPS reads our data file with the same diameters, masses, positions and velocities") {
    const std::string lmp = find_lmp();
    if (lmp.empty()) {
        WARN_MESSAGE(false,
                     "LAMMPS (lmp) is NOT INSTALLED: skipping the check that real LAMMPS reads our data files "
                     "(Debian package 'lammps'; CI installs it)");
        return;
    }
    scratch_dir dir("lammps_real");
    auto p = sample_bed(200);
    io::write_lammps_data(dir.path / "bed.data", io::to_lammps_data(p, box_lower, box_upper, {1, 2}));
    REQUIRE_MESSAGE(
        run_lmp(lmp, dir.path,
                "units si\ndimension 2\natom_style sphere\nboundary f fm p\nread_data bed.data\n"
                "write_dump all custom lammps.dump id type mass diameter x y vx vy omegaz modify format float %.17g\n"
                "write_data lammps.data\n") == 0,
        "lmp failed:\n"
            << slurp(dir.path / "lmp.out"));
    auto c = read_dump_columns(dir.path / "lammps.dump");
    REQUIRE(c["id"].size() == p.size());
    const auto relative = [](double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); };
    double worst_mass = 0.0, worst_other = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(c["id"][k]) - 1;  // atom id = particle id + 1 = index + 1 here
        REQUIRE(i < p.size());
        CHECK(c["type"][k] == (p.material[i] == 0 ? 1 : 2));
        worst_mass = std::max(worst_mass, relative(c["mass"][k], p.mass[i]));
        worst_other = std::max({worst_other, relative(c["diameter"][k], 2.0 * p.radius[i]),
                                relative(c["x"][k], p.position[i].x()), relative(c["y"][k], p.position[i].y()),
                                relative(c["vx"][k], p.velocity[i].x()), relative(c["vy"][k], p.velocity[i].y()),
                                relative(c["omegaz"][k], p.angular_velocity[i])});
    }
    MESSAGE("LAMMPS vs talus: worst relative mass difference " << worst_mass << ", other columns " << worst_other);
    CHECK(worst_mass <= 1e-12);  // LAMMPS: m = 4/3 pi r^3 rho also in 2D (the disc area pi r^2 would be off by 3/(4 r))
    CHECK(worst_other <= 1e-15);

    // And LAMMPS's own write_data output is accepted by our reader and carries the same state.
    const auto back = io::read_lammps_data(dir.path / "lammps.data");
    particle_set<space2> q;
    io::append_particles(back, q, {0, 1});
    REQUIRE(q.size() == p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(q.position[i] == p.position[i]);
        CHECK(q.velocity[i] == p.velocity[i]);
        CHECK(q.angular_velocity[i] == p.angular_velocity[i]);
        CHECK(q.radius[i] == p.radius[i]);
        CHECK(q.mass[i] == doctest::Approx(p.mass[i]).epsilon(1e-14));
    }
}

TEST_CASE("LAMMPS dump: frames are well-formed and LAMMPS's read_dump accepts them") {
    scratch_dir dir("lammps_dump");
    auto p = sample_bed(50);
    add_forces(p);
    const fs::path dump = dir.path / "particles.dump";
    {
        io::lammps_dump_writer w(dump, {1, 2}, box_lower, box_upper);
        w.write_frame(0, 0.0, p);
        for (auto& x : p.position) x += Eigen::Vector2d(1e-4, -2e-4);
        for (auto& v : p.velocity) v *= 0.5;
        w.write_frame(1000, 1e-3, p);
        CHECK_FALSE(fs::exists(dump));  // not before finish()
        w.finish();
        CHECK(w.frames() == 2);
    }
    CHECK(dir.entries() == std::vector<std::string>{"particles.dump"});
    const std::string text = slurp(dump);
    CHECK(
        text.rfind(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n51\nITEM: BOX BOUNDS ff fm pp\n0 0.32\n0 0.25\n-0.0025 0.0025\n"
            "ITEM: ATOMS id type x y z vx vy vz radius mass omegax omegay omegaz fx fy fz tqx tqy tqz\n",
            0) == 0);
    CHECK(text.find("ITEM: TIMESTEP\n1000\n") != std::string::npos);

    // The last frame holds exactly our numbers.
    std::ofstream(dir.path / "last.dump") << text.substr(text.find("ITEM: TIMESTEP\n1000"));
    auto c = read_dump_columns(dir.path / "last.dump");
    REQUIRE(c["id"].size() == p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(c["id"][i] == double(p.id[i] + 1));
        CHECK(c["x"][i] == p.position[i].x());
        CHECK(c["vy"][i] == p.velocity[i].y());
        CHECK(c["radius"][i] == p.radius[i]);
        CHECK(c["mass"][i] == p.mass[i]);
        CHECK(c["omegaz"][i] == p.angular_velocity[i]);
        CHECK(c["fx"][i] == p.force[i].x());
        CHECK(c["tqz"][i] == p.torque[i]);
        CHECK(c["z"][i] == 0.0);
    }

    const std::string lmp = find_lmp();
    if (lmp.empty()) {
        WARN_MESSAGE(false, "LAMMPS (lmp) is NOT INSTALLED: skipping the read_dump check of our dump file");
        return;
    }
    fs::remove(dir.path / "last.dump");
    auto start = sample_bed(50);
    io::write_lammps_data(dir.path / "bed.data", io::to_lammps_data(start, box_lower, box_upper, {1, 2}));
    REQUIRE_MESSAGE(run_lmp(lmp, dir.path,
                            "units si\ndimension 2\natom_style sphere\nboundary f fm p\nread_data bed.data\n"
                            "read_dump particles.dump 1000 x y vx vy box yes\n"
                            "write_dump all custom after.dump id x y vx vy modify format float %.17g\n") == 0,
                    "lmp failed:\n"
                        << slurp(dir.path / "lmp.out"));
    auto after = read_dump_columns(dir.path / "after.dump");
    REQUIRE(after["id"].size() == p.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::size_t i = static_cast<std::size_t>(after["id"][k]) - 1;
        worst =
            std::max({worst, std::abs(after["x"][k] - p.position[i].x()), std::abs(after["y"][k] - p.position[i].y()),
                      std::abs(after["vx"][k] - p.velocity[i].x()), std::abs(after["vy"][k] - p.velocity[i].y())});
    }
    MESSAGE("LAMMPS read_dump of frame 1000: worst absolute difference " << worst);
    CHECK(worst == 0.0);  // 17 significant digits both ways: exact
}

TEST_CASE("CSV: header, exact numbers, atomic at finish, refused bad rows") {
    scratch_dir dir("csv");
    const fs::path file = dir.path / "trajectory.csv";
    {
        io::csv_writer w(file, {"t", "x", "y"});
        w.row({0.0, 0.1, 1.0 / 3.0});
        w.row({1e-6, -2.5e-300, 6.02214076e23});
        CHECK_THROWS_AS(w.row({1.0, 2.0}), invalid_parameter);
        CHECK_FALSE(fs::exists(file));
        w.finish();
        CHECK(w.rows() == 2);
    }
    CHECK(slurp(file) == "t,x,y\n0,0.1,0.3333333333333333\n1e-06,-2.5e-300,6.02214076e+23\n");
    const auto table = io::read_csv(file);
    CHECK(table.columns == std::vector<std::string>{"t", "x", "y"});
    REQUIRE(table.rows.size() == 2);
    CHECK(table.rows[0][table.column("y")] == 1.0 / 3.0);
    CHECK(table.rows[1][1] == -2.5e-300);
    {
        io::csv_writer abandoned(file, {"t"});
        abandoned.row({1.0});
    }
    CHECK(slurp(file).rfind("t,x,y\n", 0) == 0);  // an abandoned writer leaves the old file
    CHECK(dir.entries() == std::vector<std::string>{"trajectory.csv"});
    CHECK_THROWS_AS(io::csv_writer(dir.path / "b.csv", {"a,b"}), invalid_parameter);
    spit(dir.path / "bad.csv", "t,x\n0,1\n1,zz\n");
    CHECK_THROWS_WITH_AS(io::read_csv(dir.path / "bad.csv"), doctest::Contains("bad.csv:3"), invalid_parameter);
}

TEST_CASE("CSV: a resumable series continues byte-identically after an interruption") {
    scratch_dir dir("csv_resume");
    const fs::path whole = dir.path / "whole.csv", resumed = dir.path / "resumed.csv";
    const auto sample = [](int k) { return std::vector<double>{k * 1e-3, std::sin(k * 0.1), 1.0 / (k + 1)}; };
    io::write_csv(whole, {"t", "x", "y"}, [&] {
        std::vector<std::vector<double>> rows;
        for (int k = 0; k < 100; ++k) rows.push_back(sample(k));
        return rows;
    }());
    std::uint64_t size = 0;
    std::size_t rows = 0;
    {
        auto w = io::csv_writer::resumable(resumed, {"t", "x", "y"});
        for (int k = 0; k < 40; ++k) w.row(sample(k));
        size = w.durable_size();  // "checkpoint"
        rows = w.rows();
        for (int k = 40; k < 55; ++k) w.row(sample(k));  // written after the checkpoint, then "killed"
        w.flush();
    }
    CHECK_FALSE(fs::exists(resumed));
    CHECK(fs::exists(dir.path / "resumed.csv.partial"));
    {
        auto w = io::csv_writer::resume(resumed, {"t", "x", "y"}, size, rows);
        for (int k = static_cast<int>(rows); k < 100; ++k) w.row(sample(k));
        w.finish();
    }
    CHECK(slurp(resumed) == slurp(whole));
    CHECK(dir.entries() == std::vector<std::string>{"resumed.csv", "whole.csv"});
    CHECK_THROWS_AS(io::csv_writer::resume(dir.path / "none.csv", {"t"}, 0, 0), std::runtime_error);
}

TEST_CASE("VTK: .vtp frames and the .pvd collection are well-formed and exact") {
    scratch_dir dir("vtk");
    auto p = sample_bed(30);
    add_forces(p);
    io::vtk_series series(dir.path);
    series.write_frame(p, 0.0);
    for (auto& x : p.position) x.y() -= 1e-3;
    const auto second = series.write_frame(p, 0.25);
    CHECK(second == dir.path / "vtk" / "particles_000001.vtp");

    const auto frames = io::read_pvd(series.pvd_path());
    REQUIRE(frames.size() == 2);
    CHECK(frames[1].time == 0.25);
    CHECK(frames[1].file == "vtk/particles_000001.vtp");

    const std::string xml = slurp(second);
    CHECK(xml.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0) == 0);
    CHECK(xml.find("NumberOfPoints=\"31\" NumberOfVerts=\"31\"") != std::string::npos);
    CHECK(xml.find("</VTKFile>") != std::string::npos);
    // Every opened element is closed.
    for (const std::string tag : {"DataArray", "PointData", "Points", "Verts", "Piece", "PolyData", "FieldData"}) {
        std::size_t opened = 0, closed = 0;
        for (std::size_t at = xml.find("<" + tag + ">"); at != std::string::npos;
             at = xml.find("<" + tag + ">", at + 1))
            ++opened;
        for (std::size_t at = xml.find("<" + tag + " "); at != std::string::npos;
             at = xml.find("<" + tag + " ", at + 1))
            ++opened;
        for (std::size_t at = xml.find("</" + tag + ">"); at != std::string::npos;
             at = xml.find("</" + tag + ">", at + 1))
            ++closed;
        CHECK_MESSAGE(opened == closed, tag);
    }
    const auto points = vtp_array(xml, "Points");
    const auto diameter = vtp_array(xml, "diameter");
    const auto velocity = vtp_array(xml, "velocity");
    const auto spin = vtp_array(xml, "angular_velocity");
    const auto force = vtp_array(xml, "force");
    const auto material = vtp_array(xml, "material");
    const auto id = vtp_array(xml, "id");
    REQUIRE(points.size() == 3 * p.size());
    REQUIRE(diameter.size() == p.size());
    REQUIRE(spin.size() == 3 * p.size());
    CHECK(vtp_array(xml, "TimeValue") == std::vector<double>{0.25});
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(points[3 * i + 1] == p.position[i].y());
        CHECK(points[3 * i + 2] == 0.0);
        CHECK(diameter[i] == 2.0 * p.radius[i]);
        CHECK(velocity[3 * i] == p.velocity[i].x());
        CHECK(spin[3 * i + 2] == p.angular_velocity[i]);
        CHECK(force[3 * i + 1] == p.force[i].y());
        CHECK(material[i] == p.material[i]);
        CHECK(id[i] == p.id[i]);
    }
    CHECK(material.back() == 1.0);
    CHECK(dir.entries() == std::vector<std::string>{"particles.pvd", "vtk"});
}

TEST_CASE("VTK: binary frames hold the same bytes, base64 encoded") {
    particle_set<space2> p;
    p.add(Eigen::Vector2d(0.5, 0.25), 0.125, 1.0, 3, body_model{});
    std::ostringstream out;
    io::write_vtp(out, p, 1.0, {.binary = true});
    const std::string xml = out.str();
    // Float64 diameter 0.25 = 0x3FD0000000000000 after an 8-byte count 8: base64 of
    // 08 00 00 00 00 00 00 00 | 00 00 00 00 00 00 D0 3F.
    CHECK(xml.find("Name=\"diameter\" NumberOfTuples=\"1\" format=\"binary\">\n          CAAAAAAAAAAAAAAAAADQPw==\n") !=
          std::string::npos);
}

TEST_CASE("archive: checkpoint records round-trip bit for bit, foreign, corrupt, truncated files are refused") {
    scratch_dir dir("archive");
    const auto p = sample_bed(40);
    const fs::path file = dir.path / "run.checkpoint";
    {
        io::archive_writer w("intruder checkpoint", 3);
        w.put("time", 1.2345678901234567);
        w.put("step", std::uint64_t{1234567});
        w.put("position", p.position);
        w.put("angular_velocity", p.angular_velocity);
        w.put("material", p.material);
        w.put("rng", std::string("13 7 42 mt19937 state"));
        io::put_particles(w, "bed", p);
        CHECK_THROWS_AS(w.put("time", 2.0), invalid_parameter);
        w.write(file);
    }
    CHECK(dir.entries() == std::vector<std::string>{"run.checkpoint"});
    const io::archive_reader r(file, "intruder checkpoint", 3);
    CHECK(r.get<double>("time") == 1.2345678901234567);
    CHECK(r.get<std::uint64_t>("step") == 1234567);
    CHECK(r.get_vectors<2>("position", p.size()) == p.position);
    CHECK(r.get_vector<double>("angular_velocity", p.size()) == p.angular_velocity);
    CHECK(r.get_vector<std::uint16_t>("material") == p.material);
    CHECK(r.get_string("rng") == "13 7 42 mt19937 state");
    const auto q = io::get_particles<space2>(r, "bed");
    CHECK(q.position == p.position);
    CHECK(q.velocity == p.velocity);
    CHECK(q.angle == p.angle);
    CHECK(q.angular_velocity == p.angular_velocity);
    CHECK(q.force == p.force);
    CHECK(q.torque == p.torque);
    CHECK(q.radius == p.radius);
    CHECK(q.mass == p.mass);
    CHECK(q.inverse_mass == p.inverse_mass);
    CHECK(q.inverse_inertia == p.inverse_inertia);
    CHECK(q.material == p.material);
    CHECK(q.id == p.id);
    {
        particle_set<space3> p3;
        p3.add(Eigen::Vector3d(1, 2, 3), 0.5, 2.0, 0, body_model{});
        p3.angular_velocity[0] = Eigen::Vector3d(0.1, 0.2, 0.3);
        io::archive_writer w3("3d", 1);
        io::put_particles(w3, "p", p3);
        w3.write(dir.path / "p3");
        const auto q3 = io::get_particles<space3>(io::archive_reader(dir.path / "p3", "3d", 1), "p");
        CHECK(q3.angular_velocity == p3.angular_velocity);
        CHECK(q3.position == p3.position);
        fs::remove(dir.path / "p3");
    }
    CHECK_THROWS_WITH_AS(r.get<double>("missing"), doctest::Contains("record 'missing' is missing"), invalid_parameter);
    CHECK_THROWS_WITH_AS(r.get<std::int64_t>("time"), doctest::Contains("holds double, expected int64"),
                         invalid_parameter);
    CHECK_THROWS_WITH_AS(r.get_vector<double>("angular_velocity", 3), doctest::Contains("expected 3"),
                         invalid_parameter);

    const std::string bytes = slurp(file);
    const auto refused = [&](const std::string& name, const std::string& contents, const std::string& expected,
                             const std::string& kind = "intruder checkpoint", std::uint32_t version = 3) {
        spit(dir.path / name, contents);
        CHECK_THROWS_WITH_AS(io::archive_reader(dir.path / name, kind, version), doctest::Contains(expected.c_str()),
                             invalid_parameter);
    };
    refused("empty", "", "empty file");
    refused("text", "LAMMPS data file\n\n2 atoms\n", "unknown file format");
    refused("cut", bytes.substr(0, bytes.size() / 2), "truncated");
    refused("cut_tail", bytes.substr(0, bytes.size() - 1), "truncated");
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    refused("flipped", flipped, "checksum mismatch");
    refused("kind", bytes, "is a 'intruder checkpoint', expected a 'bed'", "bed");
    refused("version", bytes, "format version 3, this program reads version 4", "intruder checkpoint", 4);
    CHECK_THROWS_WITH_AS(io::archive_reader(dir.path / "none", "x", 1), doctest::Contains("cannot open"),
                         invalid_parameter);
}
