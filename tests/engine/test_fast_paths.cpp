// The fast paths of the paper's model against the plain code they replace, bit for bit:
// Gear's fused corrector + predictor against its two-pass form, and the packed (two contacts per
// instruction) kernel of hertz_viscoelastic + viscous_coulomb against the generic 2D kernel.
#include "talus_include.hpp"

#include <doctest/doctest.h>
#include <cmath>

#include <cstring>
#include <random>

using namespace talus;

namespace {

using paper_contact = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
/// The same law under another name: the simulation does not recognise it, so it takes the
/// generic 2D kernel.
struct hertz_renamed : contact::hertz_viscoelastic {};
using renamed_contact = contact::model<hertz_renamed, contact::viscous_coulomb>;

template <class Contact, class Boundary, class Driver = drive::none>
using bed_sim = simulation<space2, Contact, integrate::gear<>, Boundary, Driver>;

/// A jittered, overlapping polydisperse pile with random velocities and spins, and one 6:1 disc
/// (index 0, the one a driver moves).
template <class Sim>
void fill(Sim& sim, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const body_model sphere;
    const double d = 0.01;
    sim.particles().add(Eigen::Vector2d(0.1, 0.06), 0.03, 1000, 1, sphere, Eigen::Vector2d(0.3, -0.1));
    for (int row = 0; row < 12; ++row)
        for (int col = 0; col < 20; ++col) {
            const Eigen::Vector2d x((col + 0.5 + 0.5 * (row % 2)) * 0.97 * d + 0.01 * d * u(rng),
                                    (0.5 + 0.84 * row) * d);
            if ((x - Eigen::Vector2d(0.1, 0.06)).norm() < 0.035) continue;
            const std::size_t i = sim.particles().add(x, 0.5 * d * (0.8 + 0.4 * u(rng)), 2500, 0, sphere,
                                                      Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5));
            sim.particles().angular_velocity[i] = 200.0 * (u(rng) - 0.5);
        }
}

template <class Contact>
pair_table<typename Contact::pair_parameters> table() {
    const typename Contact::pair_parameters bed{{1.5e-6}, {10.0, 0.3}}, intruder{{1.5e-6}, {10.0, 0.4}};
    pair_table<typename Contact::pair_parameters> t(2);
    t.set(0, 0, bed);
    t.set(0, 1, intruder);
    t.set(1, 1, intruder);
    return t;
}

const std::vector<material> materials{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};

std::uint64_t hash_state(const particle_set<space2>& p) {
    std::uint64_t h = 1469598103934665603ull;
    const auto mix = [&h](const auto& array) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(array.data());
        for (std::size_t b = 0; b < array.size() * sizeof(array[0]); ++b) h = (h ^ bytes[b]) * 1099511628211ull;
    };
    mix(p.position), mix(p.velocity), mix(p.angle), mix(p.angular_velocity), mix(p.force), mix(p.torque);
    return h;
}

/// A simulation seen through the plain DemSystem interface only (no predicted()), so gear<>
/// takes its two-pass predictor and corrector.
template <class Sim>
struct two_pass_view {
    using space_type = typename Sim::space_type;
    Sim& sim;
    particle_set<space_type>& particles() { return sim.particles(); }
    void evaluate_forces(double t) { sim.evaluate_forces(t); }
    void end_step(double t) { sim.end_step(t); }
    const auto& driver() const { return sim.driver(); }
    periodic_axes periodicity() const { return sim.periodicity(); }
    int threads() const { return sim.threads(); }
};

template <class Sim>
std::uint64_t run_fused(Sim sim, int steps) {
    sim.run(static_cast<std::uint64_t>(steps));
    return hash_state(sim.particles());
}

/// Gear primed from the particles (as initialize() does), then the two-pass form.
template <class Sim>
std::uint64_t run_two_pass(Sim sim, int steps) {
    integrate::gear<> gear;
    two_pass_view<Sim> view{sim};
    gear.initialize(view, sim.time(), sim.dt());
    for (int s = 0; s < steps; ++s) gear.step(view, sim.time() + s * sim.dt(), sim.dt());
    return hash_state(sim.particles());
}

}  // namespace

TEST_CASE("fused Gear pass: bit-identical to predictor and corrector run apart") {
    const auto driven = drive::oscillating(0, 0, drive::sinusoid{0.3, 40.0, 0.0});
    SUBCASE("walls, driven intruder") {
        bed_sim<paper_contact, boundary::box_walls, drive::oscillating> sim(
            materials, table<paper_contact>(), boundary::box_walls(0.0, 0.2, 0.0, 0), driven);
        fill(sim, 3);
        sim.initialize(2e-6);
        CHECK(run_fused(sim, 1000) == run_two_pass(sim, 1000));
    }
    SUBCASE("periodic x, two threads") {
        bed_sim<paper_contact, boundary::periodic_x> sim(materials, table<paper_contact>(),
                                                         boundary::periodic_x(0.0, 0.2, 0.0, 0));
        fill(sim, 4);
        sim.set_threads(2);
        sim.initialize(2e-6);
        CHECK(run_fused(sim, 1000) == run_two_pass(sim, 1000));
    }
    SUBCASE("periodic x, driven intruder, two threads") {
        bed_sim<paper_contact, boundary::periodic_x, drive::oscillating> sim(
            materials, table<paper_contact>(), boundary::periodic_x(0.0, 0.2, 0.0, 0), driven);
        fill(sim, 6);
        sim.set_threads(2);
        sim.initialize(2e-6);
        CHECK(run_fused(sim, 1000) == run_two_pass(sim, 1000));
    }
    SUBCASE("a different law (generic kernel)") {
        bed_sim<renamed_contact, boundary::box_walls, drive::oscillating> sim(
            materials, table<renamed_contact>(), boundary::box_walls(0.0, 0.2, 0.0, 0), driven);
        fill(sim, 5);
        sim.initialize(2e-6);
        CHECK(run_fused(sim, 1000) == run_two_pass(sim, 1000));
    }
}

TEST_CASE("fused Gear pass: it holds the prediction, and an edit of it between steps is honoured") {
    bed_sim<paper_contact, boundary::box_walls> a(materials, table<paper_contact>(),
                                                  boundary::box_walls(0.0, 0.2, 0.0, 0));
    fill(a, 6);
    a.initialize(2e-6);
    CHECK_FALSE(a.integrator().holds_prediction());
    a.run(100);
    REQUIRE(a.integrator().holds_prediction());
    REQUIRE(a.integrator().state().size() == 18 * a.particles().size());
    auto b = a, c = a;
    // r1 of particle 5, dof x (velocity times dt): +1e-6 adds 0.5 m/s to the velocity the next
    // forces see; the corrector moves it only by c1 times the (small) change of the acceleration.
    b.integrator().state()[18 * 5 + 3] += 1e-6;
    b.run(1);
    c.run(1);
    const double kick = 1e-6 / a.dt();
    CHECK(b.particles().velocity[5].x() - c.particles().velocity[5].x() == doctest::Approx(kick).epsilon(0.05));
    CHECK(std::abs(b.particles().velocity[4].x() - c.particles().velocity[4].x()) < 0.01 * kick);  // a neighbour
    CHECK(run_fused(b, 200) != run_fused(c, 200));
    CHECK(run_fused(c, 200) == run_fused(a, 201));
}

TEST_CASE("fused Gear pass: a new step size continues from the corrected state, as the two-pass form does") {
    // The held prediction is for t + dt; a step of another size must start from the state at t.
    using sim_type = bed_sim<paper_contact, boundary::box_walls>;
    sim_type fused(materials, table<paper_contact>(), boundary::box_walls(0.0, 0.2, 0.0, 0));
    fill(fused, 7);
    const double dt = 2e-6;
    fused.initialize(dt);
    sim_type two_pass = fused;
    integrate::gear<> gear;
    two_pass_view<sim_type> view{two_pass};
    gear.initialize(view, 0.0, dt);
    double t = 0.0;
    for (int s = 0; s < 300; ++s, t += dt) {
        fused.integrator().step(fused, t, dt);
        gear.step(view, t, dt);
    }
    REQUIRE(fused.integrator().holds_prediction());
    REQUIRE(hash_state(fused.particles()) == hash_state(two_pass.particles()));
    for (int s = 0; s < 300; ++s, t += 0.5 * dt) {
        fused.integrator().step(fused, t, 0.5 * dt);
        gear.step(view, t, 0.5 * dt);
    }
    // Equal to rounding (P^-1 P r is r only to rounding); taking the prediction for the state at t
    // would put every disc about a step's travel (up to 7e-6 m here) off.
    double largest = 0.0, travel = 0.0;
    for (std::size_t i = 0; i < fused.particles().size(); ++i) {
        largest = std::max(largest, (fused.particles().position[i] - two_pass.particles().position[i]).norm());
        travel = std::max(travel, two_pass.particles().velocity[i].norm() * dt);
    }
    MESSAGE("largest position difference " << largest << " m; largest travel per step " << travel << " m");
    CHECK(travel > 1e-8);
    CHECK(largest < 1e-12);
}

TEST_CASE("packed kernel of the paper's law: bit-identical to the generic 2D kernel") {
    const auto run = [](auto sim, int threads) {
        fill(sim, 9);
        sim.set_threads(threads);
        sim.initialize(2e-6);
        sim.run(1500);
        CHECK(sim.contacts().size() > 300);
        return hash_state(sim.particles());
    };
    const auto walls = boundary::box_walls(0.0, 0.2, 0.0, 0);
    const auto periodic = boundary::periodic_x(0.0, 0.2, 0.0, 0);
    using packed_walls = bed_sim<paper_contact, boundary::box_walls>;
    using generic_walls = bed_sim<renamed_contact, boundary::box_walls>;
    using packed_periodic = bed_sim<paper_contact, boundary::periodic_x>;
    using generic_periodic = bed_sim<renamed_contact, boundary::periodic_x>;
    for (int threads : {1, 2}) {
        CAPTURE(threads);
        CHECK(run(packed_walls(materials, table<paper_contact>(), walls), threads) ==
              run(generic_walls(materials, table<renamed_contact>(), walls), threads));
        CHECK(run(packed_periodic(materials, table<paper_contact>(), periodic), threads) ==
              run(generic_periodic(materials, table<renamed_contact>(), periodic), threads));
    }
}
