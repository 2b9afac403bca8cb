// Energy conservation: an elastic (damping 0), frictionless, polydisperse bed of 150 discs in a
// box with gravity keeps kinetic + gravitational + elastic energy over a long run.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>

using namespace talus;

namespace {

using model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
template <class Integrator>
using bed_sim = simulation<space2, model, Integrator, boundary::box_walls, drive::none>;

double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

struct energy_record {
    double initial = 0.0;        ///< total energy at t = 0 (gravitational energy from the floor)
    double final_drift = 0.0;    ///< E(t_end) - E(0)
    double max_deviation = 0.0;  ///< max |E(t) - E(0)| over the samples
    double mean_kinetic = 0.0;
    double max_elastic = 0.0;
    double max_spin = 0.0;
    std::size_t max_contacts = 0;
    std::uint64_t wall_hits = 0;  ///< samples with some particle touching a wall
};

/// 150 discs, diameters uniform in [0.8, 1.2] cm, in a 15 cm wide box: 12 columns, random
/// jitter and velocities up to 0.3 m/s; a granular gas that never settles (nothing dissipates).
template <class Integrator>
energy_record run_bed(double dt, double t_end) {
    const double d = 0.01, width = 0.15;
    model::pair_parameters pp;
    pp.normal.damping_time = 0.0;
    pp.tangential = {0.0, 0.0};
    bed_sim<Integrator> sim({material{"glass", 5e6, 0.45, 2500}}, pair_table<model::pair_parameters>(1, pp),
                            boundary::box_walls(0.0, width, 0.0));
    std::mt19937_64 rng(1);
    const body_model sphere;
    const int columns = 12;
    for (int k = 0; k < 150; ++k) {
        const int column = k % columns, row = k / columns;
        const Eigen::Vector2d x((column + 0.5) * width / columns + uniform(rng, -5e-4, 5e-4),
                                (row + 0.5) * 1.25 * d + uniform(rng, -5e-4, 5e-4));
        const Eigen::Vector2d v(uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3));
        sim.particles().add(x, uniform(rng, 0.4, 0.6) * d, 2500, 0, sphere, v);
    }
    sim.initialize(dt);
    auto total = [&sim] { return sim.kinetic_energy() + sim.gravitational_energy() + sim.elastic_energy(); };
    energy_record out;
    out.initial = total();
    const auto steps = static_cast<std::uint64_t>(std::llround(t_end / dt));
    const std::uint64_t sample_every = 50;
    std::uint64_t samples = 0;
    const auto& p = sim.particles();
    for (std::uint64_t s = 1; s <= steps; ++s) {
        sim.step();
        if (s % sample_every != 0) continue;
        ++samples;
        const double e = total();
        out.max_deviation = std::max(out.max_deviation, std::abs(e - out.initial));
        out.mean_kinetic += sim.kinetic_energy();
        out.max_elastic = std::max(out.max_elastic, sim.elastic_energy());
        out.max_contacts = std::max(out.max_contacts, sim.touching_pairs());
        bool wall = false;
        for (std::size_t i = 0; i < p.size(); ++i) {
            out.max_spin = std::max(out.max_spin, std::abs(p.angular_velocity[i]));
            wall = wall || p.position[i].x() < p.radius[i] || p.position[i].x() > width - p.radius[i] ||
                   p.position[i].y() < p.radius[i];
        }
        out.wall_hits += wall ? 1 : 0;
    }
    out.mean_kinetic /= static_cast<double>(samples);
    out.final_drift = total() - out.initial;
    return out;
}

}  // namespace

// Measured (Release, 150 discs, 1 s of simulated time, about 0.5 s of CPU per run at dt = 1e-5 s):
//   gear<>, dt = 1e-5 s: max |E - E0| / E0 = 2.9e-6 (1.9e-5 of the mean kinetic energy), final
//                        drift 2.0e-6 E0; it random-walks upward, about 3e-6 E0 per second;
//   gear<>, dt = 5e-6 s: max |E - E0| / E0 about 2e-7: the error is the integrator's, it shrinks
//                        with dt (about dt^4 here);
//   velocity Verlet, dt = 1e-5 s: 4.4e-6 E0, bounded without a secular drift (it is symplectic
//                        for position-only forces).
// E0 (0.164 J) counts gravitational energy from the floor; the mean kinetic energy is 0.026 J,
// with tens of pair and wall contacts open at any time.
TEST_CASE("energy: an elastic frictionless bed in a box keeps its total energy") {
    const auto gear = run_bed<integrate::gear<>>(1e-5, 1.0);
    MESSAGE("gear dt=1e-5: E0=" << gear.initial << " J, mean KE=" << gear.mean_kinetic
                                << " J, max |dE|/E0=" << gear.max_deviation / gear.initial
                                << ", final drift/E0=" << gear.final_drift / gear.initial
                                << ", max |dE|/KE=" << gear.max_deviation / gear.mean_kinetic);
    // It is a real test: contacts (pairs and walls) store elastic energy throughout.
    CHECK(gear.max_contacts >= 20);
    CHECK(gear.max_elastic > 1e-4 * gear.initial);
    CHECK(gear.wall_hits > 100);
    CHECK(gear.mean_kinetic > 0.1 * gear.initial);
    CHECK(gear.max_spin == 0.0);  // frictionless: no torque ever
    CHECK(gear.max_deviation < 1e-5 * gear.initial);
    CHECK(std::abs(gear.final_drift) < 1e-5 * gear.initial);

    const auto fine = run_bed<integrate::gear<>>(5e-6, 1.0);
    MESSAGE("gear dt=5e-6: max |dE|/E0=" << fine.max_deviation / fine.initial
                                         << ", final drift/E0=" << fine.final_drift / fine.initial);
    CHECK(fine.max_deviation < 1e-6 * fine.initial);
    CHECK(fine.max_deviation < 0.25 * gear.max_deviation);  // an integration error: shrinks with dt

    const auto verlet = run_bed<integrate::odeint_velocity_verlet>(1e-5, 1.0);
    MESSAGE("velocity Verlet dt=1e-5: max |dE|/E0=" << verlet.max_deviation / verlet.initial);
    CHECK(verlet.max_deviation < 1e-5 * verlet.initial);
}
