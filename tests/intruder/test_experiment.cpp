// The paper's experiment: bed preparation, free surface and depth, the drive, bed files, and the
// rise analysis. One small bed (150 discs) is prepared once and shared by the cases.
#include "intruder_include.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace talus;
using namespace talus::intruder;
namespace fs = std::filesystem;

namespace {

/// A tiny bed: 150 discs in a 12 d wide box, the intruder 5.5 d below the free surface.
bed_spec small_spec() {
    bed_spec s;
    s.particles = 150;
    s.width = 12.0;
    s.depth = 5.5;
    s.seed = 7;
    return s;
}

fs::path scratch(const std::string& name) {
    const fs::path dir = fs::path(TALUS_BINARY_DIR) / "test_experiment_scratch" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// CTest runs each case in its own process: the first to need the bed prepares it and leaves it
/// (atomically written) for the others. The preparation case always prepares afresh.
const fs::path& cached_bed_path() {
    static const fs::path path = [] {
        const fs::path dir = fs::path(TALUS_BINARY_DIR) / "test_experiment_scratch";
        fs::create_directories(dir);
        return dir / "small-bed-v1.data";
    }();
    return path;
}

const bed& small_bed() {
    static const bed b = [] {
        if (fs::exists(cached_bed_path())) return load_bed(cached_bed_path());
        auto prepared = prepare_bed<paper_simulation>(constants{}, small_spec()).first;
        save_bed(cached_bed_path(), prepared, "test_experiment small bed");
        return prepared;
    }();
    return b;
}

}  // namespace

TEST_CASE("random_source: the standard mt19937_64 sequence mapped to the unit interval by its top 53 bits") {
    random_source r(5489u);  // std::mt19937_64's default seed
    // First output of mt19937_64 with the default seed: 14514284786278117030.
    CHECK(r.uniform() == static_cast<double>(14514284786278117030ull >> 11) * 0x1.0p-53);
    random_source a(42), b(42);
    for (int k = 0; k < 1000; ++k) {
        const double x = a.uniform(0.8, 1.2);
        CHECK(x == b.uniform(0.8, 1.2));
        CHECK(x >= 0.8);
        CHECK(x < 1.2);
    }
    // The mean of many draws is 1/2 (standard error 1/sqrt(12 n) = 9e-4 for n = 1e5).
    random_source c(1);
    double sum = 0.0;
    for (int k = 0; k < 100000; ++k) sum += c.uniform();
    CHECK(sum / 1e5 == doctest::Approx(0.5).epsilon(0.005));
}

TEST_CASE("the paper's pair parameters and materials") {
    const constants ph;
    const auto table = make_interactions<paper_contact>(ph);
    CHECK(table(bed_material, bed_material).tangential.friction == 0.3);
    CHECK(table(bed_material, intruder_material).tangential.friction == 0.4);
    CHECK(table(bed_material, wall_material).tangential.friction == 0.3);
    CHECK(table(bed_material, bed_material).tangential.damping == 10.0);
    CHECK(table(bed_material, bed_material).normal.damping_time == 1.5e-6);
    CHECK(make_interactions<paper_contact>(ph, 3e-4)(bed_material, bed_material).normal.damping_time == 3e-4);
    // The paper's masses: a glass sphere of diameter d (1.308e-3 kg) and the 6 d hollow intruder (0.113 kg).
    CHECK(ph.body.mass(0.005, ph.bed_density) == doctest::Approx(1.308e-3).epsilon(1e-3));
    CHECK(ph.intruder_mass() == doctest::Approx(0.113).epsilon(1e-3));
    // A Cundall-Strack variant is one alias away and gets its stiffness from the physics.
    using variant = contact::model<contact::hertz_viscoelastic, contact::cundall_strack>;
    CHECK(make_interactions<variant>(ph)(bed_material, intruder_material).tangential.stiffness ==
          ph.tangential_stiffness);
    static_assert(intruder_system<paper_simulation>);
    static_assert(intruder_system<intruder_simulation<variant>>);
    static_assert(!intruder_system<undriven_t<paper_simulation>>);
    static_assert(intruder_system<drag_simulation>);
    static_assert(!intruder_system<undriven_t<drag_simulation>>);
    static_assert(std::is_same_v<motion_profile_t<drag_simulation>, drive::constant_velocity>);
}

namespace {
/// A profile the runner has no intruder_motion for.
struct ramp_and_hold {
    std::array<double, 6> derivatives(double) const { return {}; }
};
}  // namespace
// A prescribed velocity whose motion the runner does not know is not an intruder system.
static_assert(!intruder_system<intruder_simulation<paper_contact, integrate::gear<>, neighbor::verlet_list,
                                                   drive::prescribed_velocity<ramp_and_hold>>>);

TEST_CASE("constant_velocity: a half-cosine ramp to v, each element the time derivative of the one before") {
    const double v = 0.4, t0 = 0.1, ramp = 0.05;
    const drive::constant_velocity p{v, t0, ramp};
    // Before the start nothing moves; after the ramp x = v (t - t0 - ramp / 2).
    CHECK(p.derivatives(0.05) == std::array<double, 6>{});
    const auto after = p.derivatives(0.3);
    CHECK(after[0] == doctest::Approx(v * (0.3 - t0 - 0.5 * ramp)).epsilon(1e-14));
    CHECK(after[1] == v);
    for (int k = 2; k < 6; ++k) CHECK(after[k] == 0.0);
    // Inside the ramp: central differences of element k give element k + 1 (error ~ h^2).
    const double h = 1e-6;
    for (double t : {0.101, 0.11, 0.125, 0.14, 0.149}) {
        const auto lo = p.derivatives(t - h), hi = p.derivatives(t + h), mid = p.derivatives(t);
        for (int k = 0; k < 5; ++k) {
            const double scale = std::abs(v) * std::pow(std::numbers::pi / ramp, k);  // the size of element k + 1
            CHECK((hi[k] - lo[k]) / (2 * h) == doctest::Approx(mid[k + 1]).scale(scale).epsilon(1e-6));
        }
    }
    // The ramp starts and ends with the position, velocity and acceleration continuous: across
    // 2 ns each changes by its largest rate of change times 2 ns at most (|jerk| <= v (pi / ramp)^2 / 2;
    // 1 % for rounding).
    for (double edge : {t0, t0 + ramp}) {
        const auto a = p.derivatives(edge - 1e-9), b = p.derivatives(edge + 1e-9);
        const double span = 1.01 * 2e-9;
        CHECK(std::abs(a[0] - b[0]) <= span * v);
        CHECK(std::abs(a[1] - b[1]) <= span * std::numbers::pi * v / (2 * ramp));
        CHECK(std::abs(a[2] - b[2]) <= span * 0.5 * v * std::pow(std::numbers::pi / ramp, 2));
    }
    // Peak acceleration pi v / (2 ramp) at the middle; the ramp's distance is v ramp / 2.
    CHECK(p.derivatives(t0 + 0.5 * ramp)[2] == doctest::Approx(std::numbers::pi * v / (2 * ramp)).epsilon(1e-12));
    CHECK(p.derivatives(t0 + ramp)[0] == doctest::Approx(0.5 * v * ramp).epsilon(1e-12));
    // No ramp: v from t0 on, as before t0 too.
    const drive::constant_velocity at_once{v, t0};
    CHECK(at_once.derivatives(0.3) == std::array<double, 6>{v * (0.3 - t0), v, 0, 0, 0, 0});
    CHECK(at_once.derivatives(0.0)[0] == doctest::Approx(-v * t0).epsilon(1e-15));
}

TEST_CASE("bed protocol: time steps and damping time follow t_c ~ E^(-2/5) above the paper's 5 MPa") {
    bed_spec s;
    const bed_spec paper = s;
    s.scale_to_young_modulus(5e6);
    CHECK(s.pour_dt == paper.pour_dt);
    CHECK(s.settle_damping_time == paper.settle_damping_time);
    s.scale_to_young_modulus(1e6);  // softer: kept
    CHECK(s.relax_dt == paper.relax_dt);
    s.scale_to_young_modulus(1e8);  // (5e6 / 1e8)^0.4 = 0.30171
    CHECK(s.pour_dt == doctest::Approx(paper.pour_dt * 0.301709).epsilon(1e-5));
    CHECK(s.relax_dt == doctest::Approx(paper.relax_dt * 0.301709).epsilon(1e-5));
    CHECK(s.check_dt == doctest::Approx(paper.check_dt * 0.301709).epsilon(1e-5));
    CHECK(s.settle_damping_time == doctest::Approx(paper.settle_damping_time * 0.301709).epsilon(1e-5));
    CHECK_THROWS_AS(s.scale_to_young_modulus(0.0), invalid_parameter);
}

TEST_CASE("bed protocol at 70 GPa: a settling collision loses what it loses at 5 MPa, over as many steps") {
    // The head-on collision of two mean bed discs at 0.1 m/s, integrated accurately (theory::).
    const auto collision = [](double young_modulus, const bed_spec& spec) {
        constants ph;
        ph.young_modulus = young_modulus;
        const material glass = ph.materials()[0];
        const double r = 0.5 * ph.mean_diameter, m = ph.body.mass(r, ph.bed_density);
        return theory::viscoelastic_collision(spec.settle_damping_time, theory::pair_contact(glass, r, m, glass, r, m),
                                              0.1);
    };
    const bed_spec paper;
    bed_spec stiff;
    stiff.scale_to_young_modulus(7e10);
    const auto soft_hit = collision(5e6, paper), stiff_hit = collision(7e10, stiff);
    CHECK(stiff_hit.restitution == doctest::Approx(soft_hit.restitution).epsilon(1e-9));
    CHECK(stiff_hit.contact_time / stiff.relax_dt ==
          doctest::Approx(soft_hit.contact_time / paper.relax_dt).epsilon(1e-9));
    // Unscaled, the damping time would make the stiff collision far more dissipative (the failed
    // 70 GPa preparation of docs/figures/science/young_modulus/README.md).
    CHECK(soft_hit.restitution == doctest::Approx(0.608).epsilon(1e-2));
    CHECK(collision(7e10, paper).restitution < 0.01);
}

TEST_CASE("free surface: the mean over columns of the highest disc top") {
    particle_set<space2> p;
    const body_model b;
    // Four columns 2 cm wide; tops at 0.10, 0.12, 0.11, 0.13 m; a lower disc in each is ignored.
    const double tops[] = {0.10, 0.12, 0.11, 0.13};
    for (int c = 0; c < 4; ++c) {
        p.add(Eigen::Vector2d(0.01 + 0.02 * c, tops[c] - 0.005), 0.005, 2500, 0, b);
        p.add(Eigen::Vector2d(0.01 + 0.02 * c, 0.02), 0.005, 2500, 0, b);
    }
    CHECK(free_surface(p, 0.08, 0.02) == doctest::Approx(0.115).epsilon(1e-12));
    // A skipped particle (the intruder) does not count, even when it is the highest.
    const auto k = p.add(Eigen::Vector2d(0.05, 0.5), 0.03, 1000, 1, b);
    CHECK(free_surface(p, 0.08, 0.02) > 0.2);
    CHECK(free_surface(p, 0.08, 0.02, k) == doctest::Approx(0.115).epsilon(1e-12));
}

TEST_CASE("the deposit lattice: no overlaps, inside the walls, deterministic") {
    const constants ph;
    random_source rng(3);
    std::vector<double> diameters(300);
    for (double& d : diameters) d = 0.01 * rng.uniform(0.8, 1.2);
    particle_set<space2> p;
    detail::deposit_lattice(p, diameters, ph, 0.2, 0.0, 0.0125, 0.2, rng);
    REQUIRE(p.size() == 300);
    double worst = 1e9;
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(p.position[i].x() - p.radius[i] >= 0.0);
        CHECK(p.position[i].x() + p.radius[i] <= 0.2);
        CHECK(p.position[i].y() - p.radius[i] >= 0.0);
        CHECK(p.velocity[i].norm() <= 0.2);
        for (std::size_t j = i + 1; j < p.size(); ++j)
            worst = std::min(worst, (p.position[i] - p.position[j]).norm() - p.radius[i] - p.radius[j]);
    }
    CHECK(worst >= 0.0);
    // Rows are offset (a triangular lattice), so the deposit is not stacked columns.
    CHECK(p.position[16].x() - p.position[0].x() != doctest::Approx(0.0).epsilon(1e-3));
}

TEST_CASE("bed preparation: rest below the paper's 1e-15 J per particle, the intruder at the target depth") {
    const auto [b, report] = prepare_bed<paper_simulation>(constants{}, small_spec());
    save_bed(cached_bed_path(), b, "test_experiment small bed");
    const constants ph;
    const auto spec = small_spec();
    const double d = ph.mean_diameter;
    REQUIRE(b.has_intruder());
    CHECK(b.particles.size() == spec.particles + 1);
    CHECK(report.metrics.bed_particles == spec.particles);
    MESSAGE("bed: height " << report.metrics.bed_height / d << " d, depth " << report.metrics.depth / d
                           << " d, packing " << report.metrics.packing_fraction << ", E/particle "
                           << report.metrics.kinetic_energy_per_particle << " J, " << report.placement_attempts
                           << " attempt(s), " << report.wall_seconds << " s");
    CHECK(report.metrics.kinetic_energy_per_particle < spec.rest_energy);
    CHECK(std::abs(report.metrics.depth - spec.depth * d) <= spec.depth_tolerance * d);
    // The report describes the bed that is returned.
    const auto m = measure(b, spec.surface_column * d);
    CHECK(m.depth == report.metrics.depth);
    CHECK(m.kinetic_energy_per_particle == report.metrics.kinetic_energy_per_particle);
    // A plausible random disc packing (2D polydisperse: about 0.80 to 0.86).
    CHECK(m.packing_fraction > 0.78);
    CHECK(m.packing_fraction < 0.88);
    // Intruder in the middle, every disc inside the container.
    CHECK(std::abs(m.intruder_x - 0.5 * b.width) < 1.0 * d);
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        CHECK(b.particles.position[i].x() > 0.0);
        CHECK(b.particles.position[i].x() < b.width);
        CHECK(b.particles.position[i].y() > 0.0);
    }

    // Still at rest under the paper's own law (a = 1.5e-6 s, gamma_t = 10 N s/m, mu = 0.3/0.4).
    auto sim = make_simulation<undriven_t<paper_simulation>>(ph, b.width);
    sim.particles() = b.particles;
    sim.initialize(spec.check_dt);
    sim.run(5000);
    CHECK(sim.kinetic_energy() / static_cast<double>(b.particles.size()) < spec.rest_energy);
}

TEST_CASE(
    "a bed made with the paper's law throughout: it never meets the relaxation's target, and a timed settle takes it as it is") {
    const constants ph;
    bed_spec spec = small_spec();
    spec.paper_law_throughout = true;
    spec.max_stage_time = 1.0;
    // The paper's viscous tangential force holds nothing at rest: the quenched relaxation creeps on.
    CHECK_THROWS_AS(prepare_bed<implicit_friction_simulation>(ph, spec), simulation_failure);

    spec.friction_settle_time = 0.3;
    const auto report = prepare_bed<implicit_friction_simulation>(ph, spec).second;
    const double d = ph.mean_diameter;
    MESSAGE("friction-settled bed: packing " << report.metrics.packing_fraction << ", E/particle "
                                             << report.metrics.kinetic_energy_per_particle << " J, "
                                             << report.placement_attempts << " attempt(s)");
    CHECK(std::abs(report.metrics.depth - spec.depth * d) <= spec.depth_tolerance * d);
    // Two timed relaxations at least (the pile, the placed intruder) and the timed rest check.
    CHECK(report.settle_time >= (1.0 + report.placement_attempts) * spec.friction_settle_time + spec.check_time - 1e-9);
    // Below the pour's end, but not at rest: the viscous tangential force holds a sheared contact
    // only while it slides (at about m g / gamma_t, 1 mm/s), so the bed creeps.
    CHECK(report.metrics.kinetic_energy_per_particle < spec.pour_energy);
    CHECK(report.metrics.kinetic_energy_per_particle > spec.rest_energy);

    bed_spec frictionless = small_spec();
    frictionless.friction_settle_time = 0.3;  // times the paper's law only
    CHECK_THROWS_AS(frictionless.validate(), invalid_parameter);
    spec.friction_settle_time = -1.0;
    CHECK_THROWS_AS(spec.validate(), invalid_parameter);
}

TEST_CASE("the intruder's hole is cut where the intruder goes, also when the raise is several d (narrow bed)") {
    // 100 discs on the deposit lattice in a 10 d box, the intruder aimed 4.5 d below the top: the
    // cut discs raise the surface by ~3 d, so the cut area depends strongly on y (the hole near
    // the surface cuts fewer discs). Before the fix the hole was cut at one guess and the intruder
    // put at the next, up to 1.6 d lower: in a settled 100-disc bed it overlapped kept discs by up
    // to 1.7 d and the relaxation failed its health check at step 100.
    const constants ph;
    const double d = ph.mean_diameter, R = ph.intruder_radius(), width = 10.0 * d, x_c = 0.5 * width;
    random_source rng(1);
    std::vector<double> diameters(100);
    for (double& di : diameters) di = d * rng.uniform(1.0 - ph.diameter_spread, 1.0 + ph.diameter_spread);
    particle_set<space2> pile;
    detail::deposit_lattice(pile, diameters, ph, width, 0.0, 1.25 * d, 0.0, rng);
    const double top = free_surface(pile, width, 2.0 * d), packing = 0.6, base = top - 4.5 * d;
    // The largest disc's raise: the cut area is a step function of y, so at a step the fixed point
    // y = base + cut area(y) / (packing width) holds only to within one disc.
    const double one_disc = std::numbers::pi * 0.36 * d * d;
    for (const double box : {width, 200.0 * d}) {
        CAPTURE(box / d);
        const double cover = packing * box;
        const auto hole = detail::cut_hole(pile, x_c, base, R, cover, d);
        REQUIRE(hole.cut.size() == pile.size());
        double cut_area = 0.0, closest = 1e9;
        std::size_t cut = 0;
        for (std::size_t i = 0; i < pile.size(); ++i) {
            const double gap = (pile.position[i] - Eigen::Vector2d(x_c, hole.y)).norm() - R - pile.radius[i];
            if (hole.cut[i]) {
                ++cut, cut_area += std::numbers::pi * pile.radius[i] * pile.radius[i];
                CHECK(gap < 0.0);  // only discs that overlap the intruder are cut
            } else {
                closest = std::min(closest, gap);
            }
        }
        const double residual = base + cut_area / cover - hole.y;
        MESSAGE("box " << box / d << " d: hole at base + " << (hole.y - base) / d << " d, " << cut
                       << " discs cut, closest kept disc " << closest / d << " d away, residual " << residual / d
                       << " d");
        CHECK(closest >= 0.0);  // no kept disc overlaps the intruder
        CHECK(std::abs(residual) <= one_disc / cover + 1e-3 * d);
    }
    // The narrow box is the case that needs the iteration: a raise of several d (measured 2.97 d).
    CHECK(detail::cut_hole(pile, x_c, base, R, packing * width, d).y - base > 2.0 * d);
}

TEST_CASE("bed preparation: a shallow bed in a narrow box (100 discs, 10 d, intruder 4.5 d deep) prepares at rest") {
    bed_spec s;
    s.particles = 100;
    s.width = 10.0;
    s.depth = 4.5;
    const constants ph;
    const double d = ph.mean_diameter;
    const auto [b, report] = prepare_bed<paper_simulation>(ph, s);  // threw simulation_failure before the fix
    MESSAGE("depth " << report.metrics.depth / d << " d, height " << report.metrics.bed_height / d << " d, "
                     << report.placement_attempts << " attempt(s)");
    REQUIRE(b.has_intruder());
    CHECK(b.particles.size() == 101);
    CHECK(report.metrics.kinetic_energy_per_particle < s.rest_energy);
    CHECK(std::abs(report.metrics.depth - s.depth * d) <= s.depth_tolerance * d);
    // At rest the intruder only touches its neighbours (Hertz overlaps under the weight, << r).
    const auto& p = b.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (i != b.intruder)
            CHECK(p.radius[i] + p.radius[b.intruder] - (p.position[i] - p.position[b.intruder]).norm() <
                  0.05 * p.radius[i]);
}

TEST_CASE("bed preparation: a last attempt outside the tolerance falls back on the closest earlier one inside it") {
    // The same shallow bed with a tolerance of 0.45 d and 3 attempts: the relaxed depth errors are
    // 0.558, 0.412, 0.488 d (measured; the first two miss the aim 0.225 d, the last the
    // tolerance), so the second attempt's bed is rest-checked and returned. Without the fallback
    // this preparation fails. Should a protocol change alter the errors, the first checks say so.
    bed_spec s;
    s.particles = 100;
    s.width = 10.0;
    s.depth = 4.5;
    s.depth_tolerance = 0.45;
    s.max_placement_attempts = 3;
    const constants ph;
    const double d = ph.mean_diameter, tolerance = s.depth_tolerance * d;
    const auto [b, report] = prepare_bed<paper_simulation>(ph, s);
    const auto& e = report.depth_errors;
    MESSAGE("relaxed depth errors " << e[0] / d << ", " << e[1] / d << ", " << e[2] / d << " d; returned "
                                    << (report.metrics.depth - s.depth * d) / d << " d");
    REQUIRE(e.size() == 3);
    REQUIRE(std::abs(e[1]) > 0.5 * tolerance);  // the case: attempt 2 inside the tolerance, outside the aim,
    REQUIRE(std::abs(e[1]) <= tolerance);
    REQUIRE(std::abs(e[2]) > tolerance);  // the last attempt outside the tolerance
    CHECK(report.placement_attempts == 3);
    CHECK(std::abs(report.metrics.depth - s.depth * d - e[1]) < 0.01 * d);  // the rest check barely moves it
    CHECK(report.metrics.kinetic_energy_per_particle < s.rest_energy);
    CHECK(b.particles.size() == 101);
}

TEST_CASE("bed preparation refuses a depth that does not fit and a wall-hugging intruder") {
    auto s = small_spec();
    s.depth = 40.0;
    CHECK_THROWS_AS(prepare_bed<paper_simulation>(constants{}, s), invalid_parameter);
    s = small_spec();
    s.intruder_x = 2.0;
    CHECK_THROWS_AS(prepare_bed<paper_simulation>(constants{}, s), invalid_parameter);
    s = small_spec();
    s.particles = 0;
    CHECK_THROWS_AS(prepare_bed<paper_simulation>(constants{}, s), invalid_parameter);
    // Too few discs for the width: no depth fits (the depth range would be empty, [4, 0.82] d for
    // 60 discs in 10 d), so the refusal names the particles and how many would fit: a bed
    // H = 4 d + R + 2 d = 9 d high holds 9 d x 0.82 x 10 d / (pi/4 d^2 (1 + 0.2^2/3)) = 92.7 discs.
    s = small_spec();
    s.particles = 60;
    s.width = 10.0;
    s.depth = 4.0;
    try {
        check_bed_spec(constants{}, s);
        FAIL("expected invalid_parameter");
    } catch (const invalid_parameter& e) {
        CHECK(e.parameter() == "particles");
        CHECK(std::string(e.what()).find("at least 93 discs") != std::string::npos);
    }
    s.particles = 93;  // fits: refused for nothing
    CHECK_NOTHROW(check_bed_spec(constants{}, s));
}

namespace {
/// x(t) - x(0) of centred strokes, written out on its own.
double centred_x(const run_settings& s, double t) {
    const double w = s.angular_frequency(), A = s.amplitude;
    return w * t < std::numbers::pi ? 0.5 * A / w * (1.0 - std::cos(w * t)) : -A / w * std::cos(w * t);
}

struct recorder {
    std::vector<intruder_sample> samples;
    std::vector<double> angles;
    template <class Simulation>
    void sample(const intruder_sample& s, const Simulation& sim) {
        samples.push_back(s);
        angles.push_back(sim.particles().angle[sim.driver().particle()]);
    }
    void progress(double, std::uint64_t, std::uint64_t) {}
};
}  // namespace

TEST_CASE("resize_intruder: D -> D' at the same mass in the same bed, the overlapped discs removed, then at rest") {
    const constants ph;
    auto spec = small_spec();
    spec.relax_energy = 1e-13;  // a shorter settle before the rest check (which keeps the paper's 1e-15 J)
    spec.check_time = 0.01;
    const double d = ph.mean_diameter;
    const bed& b = small_bed();
    const std::size_t k = b.intruder;
    const Eigen::Vector2d centre = b.particles.position[k];
    const double radius = 4.0 * d;  // 6 d -> 8 d
    // Brute force: the ids of the discs the new disc does not overlap by more than the intruder's
    // deepest contact at rest (a Hertz overlap of a tiny fraction of d).
    double rest_overlap = 0.0;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        if (i != k)
            rest_overlap = std::max(rest_overlap, b.particles.radius[k] + b.particles.radius[i] -
                                                      (b.particles.position[i] - centre).norm());
    CHECK(rest_overlap < 0.05 * d);
    std::vector<std::uint32_t> expected;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        if (i == k || (b.particles.position[i] - centre).norm() >= radius + b.particles.radius[i] - rest_overlap)
            expected.push_back(b.particles.id[i]);
    const std::size_t overlapped = b.particles.size() - expected.size();
    REQUIRE(overlapped > 0);

    const auto [r, report] = resize_intruder<paper_simulation>(ph, b, radius, spec);
    CHECK(report.moved_discs == overlapped);
    REQUIRE(r.particles.size() == expected.size());
    const std::size_t j = r.intruder;
    REQUIRE(j < r.particles.size());
    CHECK(r.particles.material[j] == intruder_material);
    CHECK(r.particles.radius[j] == radius);
    CHECK(r.particles.mass[j] == b.particles.mass[k]);
    CHECK(1.0 / r.particles.inverse_inertia[j] ==
          doctest::Approx(0.4 * b.particles.mass[k] * radius * radius).epsilon(1e-14));
    // The kept discs are the bed's own, in order (ids renumbered): same radii, close to where they were.
    std::size_t w = 0;
    for (std::size_t i = 0; i < b.particles.size() && w < r.particles.size(); ++i) {
        if (w == j) {
            ++w;
            continue;
        }
        if (i == k || b.particles.id[i] != expected[w]) continue;
        CHECK(r.particles.radius[w] == b.particles.radius[i]);
        ++w;
    }
    CHECK(report.metrics.kinetic_energy_per_particle < spec.rest_energy);
    MESSAGE("resized 6 d -> 8 d: " << overlapped << " discs removed, intruder moved "
                                   << (r.particles.position[j] - centre).norm() / d << " d, " << report.settle_time
                                   << " s simulated (relaxations and rest check)");
    // The relaxation closes the gaps around the larger disc with the intruder held; released, it hardly moves.
    CHECK((r.particles.position[j] - centre).norm() < 0.5 * d);
    // At rest, every contact of the intruder is a small Hertz overlap.
    for (std::size_t i = 0; i < r.particles.size(); ++i)
        if (i != j)
            CHECK((r.particles.position[i] - r.particles.position[j]).norm() >
                  radius + r.particles.radius[i] - 0.02 * d);

    const auto [same, same_report] = resize_intruder<paper_simulation>(ph, b, b.particles.radius[k], spec);
    CHECK(same_report.moved_discs == 0);
    CHECK(same.particles.size() == b.particles.size());
    CHECK((same.particles.position[same.intruder] - centre).norm() < 0.05 * d);

    CHECK_THROWS_AS(resize_intruder<paper_simulation>(ph, b, 0.0, spec), invalid_parameter);
    CHECK_THROWS_AS(resize_intruder<paper_simulation>(ph, b, 0.7 * b.width, spec),
                    invalid_parameter);  // crosses the walls
}

TEST_CASE(
    "use_disc_bodies: m = rho pi r^2 t and I = m r^2 / 2, a body of radius 3t/4 keeps its mass, and resettle comes to rest") {
    const constants ph;
    bed b = small_bed();
    const bed before = b;
    const double d = ph.mean_diameter, t = 2.0 / 3.0 * d;
    use_disc_bodies(b, t);
    const std::size_t k = b.intruder;
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        const double r = b.particles.radius[i];
        const double rho = i == k ? ph.intruder_density : ph.bed_density;
        CHECK(b.particles.mass[i] == doctest::Approx(rho * std::numbers::pi * r * r * t).epsilon(1e-14));
        CHECK(b.particles.inverse_mass[i] == 1.0 / b.particles.mass[i]);
        CHECK(1.0 / b.particles.inverse_inertia[i] ==
              doctest::Approx(0.5 * b.particles.mass[i] * r * r).epsilon(1e-14));
        // The sphere's mass times 3t / 4r: equal at r = 3t/4 = d/2, heavier below, lighter above.
        CHECK(b.particles.mass[i] == doctest::Approx(before.particles.mass[i] * 0.75 * t / r).epsilon(1e-14));
    }
    // The intruder (r = 3 d) is 6 times lighter; per area it is 0.4 times a bed disc (rho t against
    // the bed's rho t), where as a sphere it was 2.4 times a disc of diameter d.
    CHECK(b.particles.mass[k] == doctest::Approx(before.particles.mass[k] / 6.0).epsilon(1e-14));
    // A held body stays held.
    bed held = before;
    held.particles.inverse_mass[k] = 0.0;
    held.particles.inverse_inertia[k] = 0.0;
    use_disc_bodies(held, t);
    CHECK(held.particles.inverse_mass[k] == 0.0);
    CHECK(held.particles.inverse_inertia[k] == 0.0);
    CHECK_THROWS_AS(use_disc_bodies(held, 0.0), invalid_parameter);
    // The masses survive a bed file (which stores densities: to the nearest double); the inertias come
    // back by use_disc_inertias.
    const fs::path file = scratch("disc_bodies") / "disc.data";
    save_bed(file, b, "disc bodies");
    bed reloaded = load_bed(file);
    use_disc_inertias(reloaded);
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        CHECK(reloaded.particles.mass[i] == doctest::Approx(b.particles.mass[i]).epsilon(1e-15));
        CHECK(reloaded.particles.inverse_inertia[i] == doctest::Approx(b.particles.inverse_inertia[i]).epsilon(1e-14));
    }

    // With the new weights the bed is not at rest; resettle brings it to the paper's rest.
    auto spec = small_spec();
    spec.relax_energy = 1e-13;
    spec.check_time = 0.01;
    bed settled = b;
    const auto report = resettle<paper_simulation>(ph, settled, spec);
    CHECK(report.metrics.kinetic_energy_per_particle < spec.rest_energy);
    CHECK(report.settle_steps > 0);
    CHECK(settled.particles.size() == b.particles.size());
    CHECK(settled.particles.mass == b.particles.mass);
    CHECK(settled.particles.inverse_mass[settled.intruder] ==
          b.particles.inverse_mass[k]);  // released after the held stage
    std::vector<double> moved;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
        moved.push_back((settled.particles.position[i] - b.particles.position[i]).norm());
    std::sort(moved.begin(), moved.end());
    const double median = moved[moved.size() / 2];
    MESSAGE("disc bodies resettled: median displacement "
            << median / d << " d, largest " << moved.back() / d << " d, intruder "
            << (settled.particles.position[k] - b.particles.position[k]).norm() / d << " d");
    CHECK(median > 0.0);      // the weights changed: the overlaps did
    CHECK(median < 0.5 * d);  // and the packing stayed a packing (the frictionless relaxation lets it flow a little)
    CHECK(moved.back() < 2.0 * d);
}

TEST_CASE("an intruder with a locked rotation (inverse inertia 0) keeps omega = 0 exactly, with both integrators") {
    bed b = small_bed();
    b.particles.inverse_inertia[b.intruder] = 0.0;
    b.particles.angular_velocity[b.intruder] = 0.0;  // the settled bed's residual spin (1e-10 rad/s) would stay
    b.particles.angle[b.intruder] = 0.0;             // a bed fresh from its preparation keeps the angle it turned
    const constants ph;
    run_settings spec;
    spec.amplitude = 0.3;
    spec.frequency = 10.0;
    spec.duration = 0.02;
    spec.sample_every = 1e-4;
    recorder gear_samples, implicit_samples;
    run_experiment<paper_simulation>(ph, b, spec, gear_samples);
    spec.dt = 1e-5;
    run_experiment<implicit_friction_simulation>(ph, b, spec, implicit_samples);
    for (const auto* rec : {&gear_samples, &implicit_samples}) {
        REQUIRE(rec->samples.size() > 100);
        double max_vy = 0.0;
        for (std::size_t n = 0; n < rec->samples.size(); ++n) {
            CHECK(rec->samples[n].omega == 0.0);
            CHECK(rec->angles[n] == 0.0);
            max_vy = std::max(max_vy, std::abs(rec->samples[n].vy));
        }
        CHECK(max_vy > 1e-4);  // still pushed through the bed: its y is free
    }
}

TEST_CASE("the drive imposes v_x = A sin(2 pi f t) exactly, y and the rotation stay free") {
    const auto& b = small_bed();
    const constants ph;
    run_settings spec;
    spec.amplitude = 0.3;
    spec.frequency = 10.0;  // stroke 2A/(2 pi f) = 0.95 d: fits beside the intruder wherever it settled (x0 +- 1 d)
    spec.duration = 0.03;
    spec.sample_every = 1e-4;
    recorder rec;
    const auto result = run_experiment<paper_simulation>(ph, b, spec, rec);
    REQUIRE(rec.samples.size() == 301);
    CHECK(result.samples.size() == rec.samples.size());
    const double w = 2.0 * std::numbers::pi * spec.frequency;
    const double x0 = b.particles.position[b.intruder].x(), y0 = b.particles.position[b.intruder].y();
    double max_vy = 0.0, max_omega = 0.0, max_dy = 0.0;
    for (const auto& s : rec.samples) {
        CHECK(s.vx == doctest::Approx(spec.amplitude * std::sin(w * s.t)).epsilon(1e-12).scale(1e-12));
        CHECK(s.x == doctest::Approx(x0 + spec.amplitude / w * (1.0 - std::cos(w * s.t))).epsilon(1e-12));
        CHECK(s.rise == s.y - y0);
        max_vy = std::max(max_vy, std::abs(s.vy));
        max_omega = std::max(max_omega, std::abs(s.omega));
        max_dy = std::max(max_dy, std::abs(s.y - y0));
    }
    MESSAGE("free intruder dofs: max |vy| " << max_vy << " m/s, max |omega| " << max_omega << " rad/s, max |dy| "
                                            << max_dy << " m");
    // Pushed through the bed at up to 0.3 m/s, the intruder moves vertically and turns.
    CHECK(max_vy > 1e-4);
    CHECK(max_omega > 1e-2);
    CHECK(max_dy > 1e-7);
    // The rotation is integrated: the angle follows the angular velocity.
    CHECK(std::abs(rec.angles.back() - rec.angles.front()) > 1e-6);
    // A stroke that would hit a wall is refused, naming the amplitude.
    spec.amplitude = 2.0;
    try {
        run_experiment<paper_simulation>(ph, b, spec);
        FAIL("expected invalid_parameter");
    } catch (const invalid_parameter& e) {
        CHECK(e.parameter() == "amplitude");
    }
}

TEST_CASE(
    "centred strokes: half speed over the first half period, then x = -A/w cos w t, continuous, its derivatives exact") {
    const double A = 0.8, f = 12.0, w = 2.0 * std::numbers::pi * f, T = 1.0 / f;
    const drive::sinusoid paper{A, f, 0.0}, centred{A, f, 0.0, 0.5};
    for (double t : {0.0, 0.1 * T, 0.3 * T, 0.49 * T}) {
        const auto p = paper.derivatives(t), c = centred.derivatives(t);
        for (int k = 0; k < 6; ++k) CHECK(c[k] == doctest::Approx(0.5 * p[k]).scale(1e-12));
    }
    for (double t : {0.51 * T, 0.75 * T, 1.3 * T, 7.77 * T}) {
        const auto p = paper.derivatives(t), c = centred.derivatives(t);
        CHECK(std::abs(c[0] + A / w * std::cos(w * t)) < 1e-12 * A / w);
        for (int k = 1; k < 6; ++k) CHECK(c[k] == p[k]);
    }
    // Continuous in x and v at the half period; each derivative that of the one before (centred
    // differences away from the half period's acceleration jump).
    const double h = 1e-7 * T;
    CHECK(centred.derivatives(0.5 * T + h)[0] == doctest::Approx(centred.derivatives(0.5 * T - h)[0]).epsilon(1e-9));
    CHECK(std::abs(centred.derivatives(0.5 * T + h)[1]) < 1e-5 * A);
    for (double t : {0.2 * T, 0.8 * T, 3.1 * T})
        for (int k = 0; k < 5; ++k) {
            const double numeric = (centred.derivatives(t + h)[k] - centred.derivatives(t - h)[k]) / (2 * h);
            CHECK(numeric == doctest::Approx(centred.derivatives(t)[k + 1]).epsilon(1e-6));
        }
    // The reach the checks use: [-A/w, A/w] instead of [0, 2A/w]; the unscaled profile is the paper's.
    run_settings s;
    s.amplitude = A;
    s.frequency = f;
    CHECK(intruder_motion<drive::sinusoid>::reach(s) == std::pair<double, double>{0.0, 2.0 * A / w});
    s.centred_strokes = true;
    CHECK(intruder_motion<drive::sinusoid>::reach(s).first == doctest::Approx(-A / w));
    CHECK(intruder_motion<drive::sinusoid>::reach(s).second == doctest::Approx(A / w));
    CHECK(intruder_motion<drive::sinusoid>::profile(s).first_half_stroke == 0.5);
    // In a run the intruder's x follows it: strokes from x0 - A/w to x0 + A/w.
    const auto& b = small_bed();
    const constants ph;
    run_settings run;
    run.amplitude = 0.3;
    run.frequency = 10.0;
    run.duration = 0.25;
    run.sample_every = 1e-4;
    run.dt = 1e-5;
    run.centred_strokes = true;
    recorder rec;
    run_experiment<implicit_friction_simulation>(ph, b, run, rec);
    const double x0 = b.particles.position[b.intruder].x(), reach = run.amplitude / run.angular_frequency();
    double lo = 0.0, hi = 0.0;
    for (const auto& x : rec.samples) {
        CHECK(std::abs(x.x - x0 - centred_x(run, x.t)) < 1e-12);
        lo = std::min(lo, x.x - x0), hi = std::max(hi, x.x - x0);
    }
    CHECK(lo == doctest::Approx(-reach).epsilon(1e-3));
    CHECK(hi == doctest::Approx(reach).epsilon(1e-3));
}

TEST_CASE(
    "a drag imposes the ramp to v_x = v exactly, y and the rotation stay free, and a drag into a wall is refused") {
    const auto& b = small_bed();
    const constants ph;
    run_settings spec;
    spec.speed = 0.2;
    spec.ramp_time = 0.01;
    spec.duration = 0.03;  // 0.2 m/s (0.03 - 0.005) s = 0.5 d
    spec.sample_every = 1e-4;
    spec.frequency = 0.0;  // not the drag's: not looked at
    recorder rec;
    const auto result = run_experiment<drag_simulation>(ph, b, spec, rec);
    REQUIRE(rec.samples.size() == 301);
    const drive::constant_velocity profile{0.2, 0.0, 0.01};
    const double x0 = b.particles.position[b.intruder].x(), y0 = b.particles.position[b.intruder].y();
    double max_vy = 0.0, max_omega = 0.0;
    for (const auto& s : rec.samples) {
        const auto k = profile.derivatives(s.t);
        CHECK(s.vx == doctest::Approx(k[1]).epsilon(1e-12).scale(1e-12));
        CHECK(s.x == doctest::Approx(x0 + k[0]).epsilon(1e-12));
        CHECK(s.rise == s.y - y0);
        max_vy = std::max(max_vy, std::abs(s.vy));
        max_omega = std::max(max_omega, std::abs(s.omega));
    }
    CHECK(rec.samples.back().x == doctest::Approx(x0 + 0.2 * 0.025).epsilon(1e-12));
    CHECK(max_vy > 1e-4);  // pushed into the discs ahead, the intruder moves vertically and turns
    CHECK(max_omega > 1e-2);
    CHECK(result.stroke_lower == x0);
    CHECK(result.stroke_upper == doctest::Approx(x0 + 0.2 * 0.025).epsilon(1e-14));
    // No period to average over: the final rise is the last sample's.
    CHECK(result.analysis.final_rise == rec.samples.back().rise);
    // Towards the left wall.
    spec.speed = -0.2;
    spec.duration = 0.004;  // still in the ramp: x - x0 = v/2 (t - sin(pi t / ramp) ramp / pi)
    const auto left = run_experiment<drag_simulation>(ph, b, spec);
    CHECK(left.stroke_upper == x0);
    CHECK(left.stroke_lower ==
          doctest::Approx(x0 - 0.1 * (0.004 - std::sin(std::numbers::pi * 0.4) * 0.01 / std::numbers::pi))
              .epsilon(1e-14));
    CHECK(left.samples.back().x < x0);
    // Refusals name the drag's own fields.
    const auto refused = [&](run_settings bad) {
        try {
            run_experiment<drag_simulation>(ph, b, bad);
        } catch (const invalid_parameter& e) {
            return e.parameter();
        }
        return std::string("nothing");
    };
    spec.speed = 2.0;
    spec.duration = 0.03;  // 5 d: into the wall
    CHECK(refused(spec) == "speed");
    spec.speed = 0.2;
    spec.ramp_time = -0.01;
    CHECK(refused(spec) == "ramp time");
    spec.ramp_time = 0.01;
    spec.speed = std::nan("");
    CHECK(refused(spec) == "speed");
    // The oscillation checks its own fields: a zero frequency is refused there.
    run_settings oscillation;
    oscillation.frequency = 0.0;
    CHECK_THROWS_AS(check_stroke(b, ph, oscillation), invalid_parameter);
}

TEST_CASE("a saved bed reloads bit-identically and runs identically") {
    const auto& b = small_bed();
    const auto dir = scratch("reload");
    save_bed(dir / "bed.data", b, "test bed");
    const bed c = load_bed(dir / "bed.data");
    REQUIRE(c.particles.size() == b.particles.size());
    CHECK(c.intruder == b.intruder);
    CHECK(c.width == b.width);
    const auto& p = b.particles;
    const auto& q = c.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(q.position[i] == p.position[i]);
        CHECK(q.velocity[i] == p.velocity[i]);
        CHECK(q.angular_velocity[i] == p.angular_velocity[i]);
        CHECK(q.radius[i] == p.radius[i]);
        CHECK(q.mass[i] == p.mass[i]);
        CHECK(q.inverse_mass[i] == p.inverse_mass[i]);
        CHECK(q.inverse_inertia[i] == p.inverse_inertia[i]);
        CHECK(q.material[i] == p.material[i]);
        CHECK(q.id[i] == p.id[i]);
    }
    // Same bed, same run, bit for bit.
    run_settings spec;
    spec.amplitude = 0.2;
    spec.frequency = 5.0;
    spec.duration = 0.004;
    const auto r1 = run_experiment<paper_simulation>(constants{}, b, spec);
    const auto r2 = run_experiment<paper_simulation>(constants{}, c, spec);
    REQUIRE(r1.samples.size() == r2.samples.size());
    for (std::size_t k = 0; k < r1.samples.size(); ++k) {
        CHECK(r1.samples[k].y == r2.samples[k].y);
        CHECK(r1.samples[k].omega == r2.samples[k].omega);
    }
    // A file with two intruders is refused, naming the file.
    auto data = io::read_lammps_data(dir / "bed.data");
    data.atoms[0].type = io::lammps_type_intruder;
    io::write_lammps_data(dir / "two.data", data);
    CHECK_THROWS_AS(load_bed(dir / "two.data"), invalid_parameter);
}

namespace {
/// Stops a run (by throwing) once it has passed `stop_after` steps: a killed process.
struct interrupt_after {
    std::uint64_t stop_after;
    template <class Simulation>
    void sample(const intruder_sample&, const Simulation&) {}
    void progress(double, std::uint64_t step, std::uint64_t) {
        if (step > stop_after) throw std::runtime_error("interrupted");
    }
};
/// Records the step the run starts from (0, or where it resumed).
struct first_step {
    std::uint64_t* out;
    bool seen = false;
    template <class Simulation>
    void sample(const intruder_sample&, const Simulation&) {}
    void progress(double, std::uint64_t step, std::uint64_t) {
        if (!seen) *out = step, seen = true;
    }
};
}  // namespace

TEST_CASE("an interrupted run continues from its checkpoint and ends bit-identical") {
    const auto& b = small_bed();
    const auto dir = scratch("run-checkpoint");
    run_settings spec;
    spec.amplitude = 0.3;
    spec.frequency = 20.0;
    spec.duration = 0.006;
    spec.dt = 5e-7;
    spec.sample_every = 5e-4;
    const auto whole = run_experiment<paper_simulation>(constants{}, b, spec);

    // Checkpoints every 0.002 s (4000 steps); killed at step 9000: resumes at 8000.
    const run_checkpoint cp{dir / "run.checkpoint", 0.002, "case 1"};
    CHECK_THROWS_WITH(run_experiment<paper_simulation>(constants{}, b, spec, interrupt_after{9000}, 2.0, cp),
                      "interrupted");
    REQUIRE(fs::exists(cp.file));
    std::uint64_t resumed_from = 0;
    const auto resumed = run_experiment<paper_simulation>(constants{}, b, spec, first_step{&resumed_from}, 2.0, cp);
    CHECK(resumed_from == 8000);
    CHECK_FALSE(fs::exists(cp.file));  // removed on completion
    REQUIRE(resumed.samples.size() == whole.samples.size());
    for (std::size_t k = 0; k < whole.samples.size(); ++k) {
        CHECK(resumed.samples[k].t == whole.samples[k].t);
        CHECK(resumed.samples[k].x == whole.samples[k].x);
        CHECK(resumed.samples[k].y == whole.samples[k].y);
        CHECK(resumed.samples[k].omega == whole.samples[k].omega);
        CHECK(resumed.samples[k].depth == whole.samples[k].depth);
    }
    CHECK(resumed.analysis.initial_rise_rate == whole.analysis.initial_rise_rate);

    // A checkpoint of another run (other fingerprint) is not resumed: the run starts at step 0.
    CHECK_THROWS(run_experiment<paper_simulation>(constants{}, b, spec, interrupt_after{5000}, 2.0, cp));
    const run_checkpoint other{cp.file, cp.every, "case 2"};
    resumed_from = 1;
    const auto fresh = run_experiment<paper_simulation>(constants{}, b, spec, first_step{&resumed_from}, 2.0, other);
    CHECK(resumed_from == 0);
    CHECK(fresh.samples.back().y == whole.samples.back().y);
    CHECK_THROWS_AS(
        run_experiment<paper_simulation>(constants{}, b, spec, null_observer{}, 2.0, run_checkpoint{cp.file, -1.0, ""}),
        invalid_parameter);
}

TEST_CASE("a run whose integrator has no checkpoint support runs without one and refuses a checkpoint") {
    using verlet_simulation = intruder_simulation<paper_contact, integrate::odeint_velocity_verlet>;
    static_assert(!io::checkpointable_simulation<verlet_simulation>);
    const auto& b = small_bed();
    run_settings spec;
    spec.amplitude = 0.3;
    spec.frequency = 20.0;
    spec.duration = 2e-4;
    spec.dt = 5e-7;
    spec.sample_every = 1e-4;
    CHECK(run_experiment<verlet_simulation>(constants{}, b, spec).samples.size() == 3);
    const auto dir = scratch("run-checkpoint-verlet");
    const run_checkpoint cp{dir / "run.checkpoint", 1e-4, "verlet"};
    CHECK_THROWS_WITH_AS(run_experiment<verlet_simulation>(constants{}, b, spec, null_observer{}, 2.0, cp),
                         doctest::Contains("no checkpoint support"), invalid_parameter);
    CHECK_FALSE(fs::exists(cp.file));
}

TEST_CASE("rise analysis: initial rise rate, final rise, status") {
    run_settings spec;
    spec.frequency = 2.0;
    spec.initial_window = 1.5;
    const double d = 0.01, surface_reach = 0.04, settled = 0.5 * d;
    auto series = [&](auto y_of_t, double t_end, double depth0) {
        std::vector<intruder_sample> s;
        for (int k = 0; k <= static_cast<int>(std::lround(t_end / 1e-3)); ++k) {
            const double t = k * 1e-3, y = y_of_t(t);
            s.push_back({t, 0.0, y, y - y_of_t(0.0), 0, 0, 0, depth0 - (y - y_of_t(0.0))});
        }
        return s;
    };
    // Rising at 2 cm/s with a bob of 1 mm at the drive frequency (zero at t = 0 and 1.5 s).
    const auto rising =
        series([](double t) { return 0.3 + 0.02 * t + 0.001 * std::sin(4 * std::numbers::pi * t); }, 3.0, 0.37);
    auto a = analyse_rise(rising, spec, surface_reach, settled);
    CHECK(a.initial_window == doctest::Approx(1.5));
    CHECK(a.initial_rise_rate == doctest::Approx(0.02).epsilon(1e-9));
    CHECK(a.initial_rise_rate_fit == doctest::Approx(0.02).epsilon(0.05));
    // Final rise: the mean over the last period (t in [2.5, 3]) of 0.02 t (+ the bob, averaging out).
    CHECK(a.final_rise == doctest::Approx(0.02 * 2.75).epsilon(0.01));
    CHECK(a.final_rate == doctest::Approx(0.02).epsilon(0.05));
    CHECK(a.status == rise_status::still_moving);
    CHECK(std::isnan(a.surface_time));

    // Reaching the surface: depth 0.05 m at the start, rising at 2 cm/s: depth 0.04 m at t = 0.5 s.
    const auto surfacing = series([](double t) { return 0.3 + 0.02 * t; }, 1.0, 0.05);
    a = analyse_rise(surfacing, spec, surface_reach, settled);
    CHECK(a.status == rise_status::reached_surface);
    CHECK(a.surface_time == doctest::Approx(0.5).epsilon(1e-6));
    CHECK(a.initial_window == doctest::Approx(1.0));  // shorter run: the window is the run

    // Sinking 1 cm over the first second, then still: settled, final rise -1 cm.
    const auto sinking = series([](double t) { return 0.3 - 0.01 * std::min(t, 1.0); }, 4.0, 0.37);
    a = analyse_rise(sinking, spec, surface_reach, settled);
    CHECK(a.status == rise_status::settled);
    CHECK(a.final_rise == doctest::Approx(-0.01).epsilon(1e-9));
    CHECK(a.initial_rise_rate == doctest::Approx(-0.01 / 1.5).epsilon(1e-9));
    CHECK(to_string(a.status) == "settled");
}

TEST_CASE("trajectory columns") {
    const std::vector<std::string> expected{"t", "x", "y", "rise", "vx", "vy", "omega", "depth"};
    CHECK(sample_columns() == expected);
}
