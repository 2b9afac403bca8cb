// The 2D hot loop (flat arrays, register accumulation, threaded gather) against the generic
// pair_force summed by brute force, and bit-identity across thread counts.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <random>

using namespace talus;

namespace {

template <class Contact, class Boundary>
using bed_sim = simulation<space2, Contact, integrate::gear<>, Boundary, drive::none>;

/// A jittered, overlapping polydisperse pile with random velocities and spins, and one 6:1 disc.
template <class Sim>
void fill(Sim& sim, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const body_model sphere;
    const double d = 0.01;
    for (int row = 0; row < 12; ++row)
        for (int col = 0; col < 20; ++col) {
            const Eigen::Vector2d x((col + 0.5 + 0.5 * (row % 2)) * 0.97 * d + 0.01 * d * u(rng),
                                    (0.5 + 0.84 * row) * d);
            if ((x - Eigen::Vector2d(0.1, 0.06)).norm() < 0.035) continue;
            const std::size_t i = sim.particles().add(x, 0.5 * d * (0.8 + 0.4 * u(rng)), 2500, 0, sphere,
                                                      Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5));
            sim.particles().angular_velocity[i] = 200.0 * (u(rng) - 0.5);
        }
    sim.particles().add(Eigen::Vector2d(0.1, 0.06), 0.03, 1000, 1, sphere, Eigen::Vector2d(0.3, -0.1));
}

template <class Contact>
pair_table<typename Contact::pair_parameters> table(const typename Contact::pair_parameters& p) {
    pair_table<typename Contact::pair_parameters> t(2);
    t.set(0, 0, p);
    t.set(0, 1, p);
    t.set(1, 1, p);
    return t;
}

std::uint64_t hash_state(const particle_set<space2>& p) {
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](double v) {
        std::uint64_t b;
        std::memcpy(&b, &v, 8);
        h = (h ^ b) * 1099511628211ull;
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
        mix(p.position[i].x());
        mix(p.position[i].y());
        mix(p.velocity[i].x());
        mix(p.velocity[i].y());
        mix(p.angle[i]);
        mix(p.angular_velocity[i]);
        mix(p.force[i].x());
        mix(p.force[i].y());
        mix(p.torque[i]);
    }
    return h;
}

}  // namespace

using hertz_coulomb = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using linear_strack = contact::model<contact::linear_spring_dashpot, contact::cundall_strack>;

// Each model names its kernel (contact::kernel_of); the engine packs only a packed_2d_kernel.
static_assert(std::same_as<contact::kernel_of<hertz_coulomb>, contact::kernels::hertz_coulomb_2d>);
static_assert(std::same_as<contact::kernel_of<linear_strack>, contact::kernels::generic>);
static_assert(std::same_as<contact::kernel_of<struct model_naming_no_kernel>, contact::kernels::generic>);
static_assert(!contact::kernels::packed_2d_kernel<contact::kernels::generic>);
#if defined(__SSE2__)
static_assert(contact::kernels::packed_2d_kernel<contact::kernels::hertz_coulomb_2d>);
#endif

TEST_CASE_TEMPLATE("2D kernel equals the generic pair_force summed over all pairs", Contact, hertz_coulomb,
                   linear_strack) {
    const std::vector<material> mats{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};
    typename Contact::pair_parameters params{};
    using S = bed_sim<Contact, boundary::box_walls>;
    S sim(mats, table<Contact>(params), boundary::box_walls(0.0, 0.2, 0.0, 0));
    fill(sim, 7);
    sim.gravity().setZero();
    sim.initialize(1e-6);  // evaluates forces once through the kernel
    const auto& p = sim.particles();
    std::vector<Eigen::Vector2d> f(p.size(), Eigen::Vector2d::Zero());
    std::vector<double> tq(p.size(), 0.0);
    std::size_t touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const Eigen::Vector2d d = p.position[j] - p.position[i];
            const double overlap = p.radius[i] + p.radius[j] - d.norm();
            if (overlap <= 0) continue;
            ++touching;
            const double ri = p.radius[i], rj = p.radius[j], mi = p.mass[i], mj = p.mass[j];
            const auto cache = Contact::make_cache(
                {mats[p.material[i]], mats[p.material[j]], ri * rj / (ri + rj), mi * mj / (mi + mj)}, params);
            typename S::history_type h{}, out{};
            const auto r = S::pair_force(cache, d.normalized(), overlap, ri, rj, p.velocity[i], p.velocity[j],
                                         p.angular_velocity[i], p.angular_velocity[j], h, 0.0, &out);
            f[i] += r.force;
            f[j] -= r.force;
            tq[i] += r.torque_first;
            tq[j] += r.torque_second;
        }
    REQUIRE(touching > 150);
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        // Walls are added by the same pair_force in both, so subtract nothing: compare pairs + walls.
        Eigen::Vector2d wall = Eigen::Vector2d::Zero();
        double wall_tq = 0.0;
        sim.boundary().for_each_wall_contact(
            p.position[i], p.radius[i], [&](std::size_t, double overlap, const Eigen::Vector2d& n) {
                const auto cache = Contact::make_cache({mats[p.material[i]], mats[0], p.radius[i], p.mass[i]}, params);
                typename S::history_type h{}, out{};
                const auto r = S::pair_force(cache, n, overlap, p.radius[i], 0.0, p.velocity[i],
                                             Eigen::Vector2d::Zero(), p.angular_velocity[i], 0.0, h, 0.0, &out);
                wall += r.force;
                wall_tq += r.torque_first;
            });
        worst = std::max(worst, (p.force[i] - f[i] - wall).norm());
        worst = std::max(worst, std::abs(p.torque[i] - tq[i] - wall_tq) / p.radius[i]);
        scale = std::max(scale, f[i].norm());
    }
    CHECK(worst <= 1e-12 * scale);
}

TEST_CASE("results are bit-identical for 1, 2 and 3 threads") {
    const std::vector<material> mats{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};
    auto run = [&](int threads, auto boundary, auto params) {
        using Contact = std::conditional_t<std::is_same_v<decltype(params), hertz_coulomb::pair_parameters>,
                                           hertz_coulomb, linear_strack>;
        bed_sim<Contact, decltype(boundary)> sim(mats, table<Contact>(params), boundary);
        fill(sim, 11);
        sim.set_threads(threads);
        sim.initialize(2e-6);
        sim.run(1500);
        return hash_state(sim.particles());
    };
    const hertz_coulomb::pair_parameters hc{{1.5e-6}, {10.0, 0.3}};
    const linear_strack::pair_parameters ls{{2e4, 0.7}, {1e4, 1.0, 0.4}};
    const auto walls = boundary::box_walls(0.0, 0.2, 0.0, 0);
    const auto periodic = boundary::periodic_x(0.0, 0.2, 0.0, 0);
    for (int t : {2, 3}) {
        CHECK(run(1, walls, hc) == run(t, walls, hc));
        CHECK(run(1, periodic, hc) == run(t, periodic, hc));
        CHECK(run(1, walls, ls) == run(t, walls, ls));
    }
}
