// Determinism of a full run: the same inputs and seed give bit-identical states across runs and
// thread counts, with walls or a periodic seam, a driven intruder, contact history and many
// neighbour-list rebuilds (tests/contact/test_kernel.cpp covers the pair-force kernel alone).
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <random>

using namespace talus;

namespace {

using hertz_coulomb = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using linear_strack = contact::model<contact::linear_spring_dashpot, contact::cundall_strack>;

struct run_result {
    std::vector<double> state;  ///< every particle array, flattened
    std::size_t builds = 0;
    std::size_t touching = 0;
};

/// A random polydisperse pile (seeded) with a 6:1 intruder driven at v_x = A sin(2 pi f t).
template <class Contact, class Boundary>
run_result run(unsigned seed, int threads, std::uint64_t steps) {
    using Sim = simulation<space2, Contact, integrate::gear<>, Boundary, drive::oscillating>;
    typename Contact::pair_parameters pp{};
    if constexpr (std::is_same_v<Contact, hertz_coulomb>) pp = {{1.5e-6}, {1.0, 0.3}};
    else pp = {{2e4, 0.7}, {1e4, 0.5, 0.4}};
    Sim sim({{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}},
            pair_table<typename Contact::pair_parameters>(2, pp), Boundary(0.0, 0.16, 0.0, 0),
            drive::oscillating(0, 0, drive::sinusoid{0.5, 40.0, 0.0}), neighbor::verlet_list(5e-4));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const body_model sphere;
    auto& p = sim.particles();
    p.add(Eigen::Vector2d(0.08, 0.06), 0.03, 1000, 1, sphere);
    for (int row = 0; row < 11; ++row)
        for (int col = 0; col < 15; ++col) {
            const Eigen::Vector2d x((col + 0.5 + 0.5 * (row % 2)) * 0.0095 + 1e-4 * u(rng), 0.005 + 0.0082 * row);
            if ((x - p.position[0]).norm() < 0.036) continue;
            const auto i = p.add(x, 0.005 * (0.9 + 0.1 * u(rng)), 2500, 0, sphere,
                                 Eigen::Vector2d(0.2 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5)));
            p.angular_velocity[i] = 20.0 * (u(rng) - 0.5);
        }
    sim.set_threads(threads);
    sim.initialize(2e-6);
    sim.run(steps);
    run_result out;
    for (std::size_t i = 0; i < p.size(); ++i) {
        out.state.insert(out.state.end(),
                         {p.position[i].x(), p.position[i].y(), p.velocity[i].x(), p.velocity[i].y(), p.angle[i],
                          p.angular_velocity[i], p.force[i].x(), p.force[i].y(), p.torque[i]});
    }
    out.builds = sim.neighbors().build_count();
    out.touching = sim.touching_pairs();
    return out;
}

bool same_bits(const run_result& a, const run_result& b) {
    return a.state.size() == b.state.size() &&
           std::memcmp(a.state.data(), b.state.data(), a.state.size() * sizeof(double)) == 0;
}

template <class Contact, class Boundary>
void check_deterministic() {
    const std::uint64_t steps = 1500;
    const auto reference = run<Contact, Boundary>(9, 1, steps);
    MESSAGE((reference.state.size() / 9) << " particles, " << reference.builds << " neighbour builds, "
                                         << reference.touching << " touching pairs at the end");
    CHECK(reference.builds >= 10);
    CHECK(reference.touching > 10);
    CHECK(same_bits(reference, run<Contact, Boundary>(9, 1, steps)));  // another run
    CHECK(same_bits(reference, run<Contact, Boundary>(9, 2, steps)));  // threads
    CHECK(same_bits(reference, run<Contact, Boundary>(9, 3, steps)));
    CHECK_FALSE(same_bits(reference, run<Contact, Boundary>(10, 1, steps)));  // the seed matters
}

}  // namespace

TEST_CASE(
    "determinism: Hertz + viscous Coulomb, box walls, driven intruder: runs and 1/2/3 threads agree bit for bit") {
    check_deterministic<hertz_coulomb, boundary::box_walls>();
}
TEST_CASE("determinism: linear + Cundall-Strack (history), periodic x, driven intruder: runs and 1/2/3 threads agree") {
    check_deterministic<linear_strack, boundary::periodic_x>();
}
