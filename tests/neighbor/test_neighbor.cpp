// Neighbour search: verlet_list (linked cells, large particles apart) against brute_force.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace talus;

static_assert(neighbor::neighbor_search<neighbor::verlet_list>);
static_assert(neighbor::neighbor_search<neighbor::brute_force>);

namespace {

/// Uniform in [lo, hi) from the raw 64-bit engine, so the sets are the same on every library.
double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}

constexpr double small_radius = 0.005;  // bed radii in [0.8, 1.2] x this
constexpr double width = 0.3, height = 0.2;

/// `n` discs of radius [0.8, 1.2] r at random positions (overlaps allowed: a harder test than a
/// packing), plus one 6:1 particle at `large_at`.
template <class Space = space2>
particle_set<Space> random_set(std::uint64_t seed, std::size_t n, const typename Space::vector& large_at) {
    std::mt19937_64 rng(seed);
    particle_set<Space> p;
    const body_model sphere;
    p.add(large_at, 6.0 * small_radius, 1000.0, 1, sphere);
    for (std::size_t k = 0; k < n; ++k) {
        typename Space::vector x;
        x[0] = uniform(rng, 0.0, width);
        for (int a = 1; a < Space::dim; ++a) x[a] = uniform(rng, 0.0, height);
        p.add(x, uniform(rng, 0.8, 1.2) * small_radius, 2500.0, 0, sphere);
    }
    return p;
}

periodic_axes open_axes() {
    return {};
}
periodic_axes periodic_x_axes() {
    periodic_axes axes;
    axes.periodic[0] = true;
    axes.lower[0] = 0.0;
    axes.length[0] = width;
    return axes;
}

bool strictly_sorted(std::span<const neighbor::index_pair> pairs) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (pairs[k].i >= pairs[k].j) return false;
        if (k > 0 && !(pairs[k - 1] < pairs[k])) return false;
    }
    return true;
}

template <class Space>
void check_equal_to_brute_force(const particle_set<Space>& p, const periodic_axes& axes, double skin) {
    neighbor::verlet_list verlet(skin);
    neighbor::brute_force brute(skin);
    verlet.build(p, axes);
    brute.build(p, axes);
    const auto a = verlet.pairs();
    const auto b = brute.pairs();
    CHECK(strictly_sorted(a));
    CHECK(strictly_sorted(b));
    REQUIRE(a.size() == b.size());
    CHECK(std::equal(a.begin(), a.end(), b.begin()));
    // The 6:1 particle (index 0) is handled apart and still finds its neighbours.
    CHECK(verlet.large_particles().size() == 1);
    CHECK(std::count_if(b.begin(), b.end(), [](const auto& q) { return q.i == 0; }) > 0);
}

/// Every pair that touches (surface gap < 0) now.
template <class Space>
std::vector<neighbor::index_pair> touching(const particle_set<Space>& p, const periodic_axes& axes) {
    neighbor::brute_force exact(0.0);
    exact.build(p, axes);
    return {exact.pairs().begin(), exact.pairs().end()};
}

}  // namespace

TEST_CASE("verlet_list equals brute_force for random polydisperse sets with a 6:1 particle") {
    const double skin = 0.1 * 2.0 * small_radius;
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        CAPTURE(seed);
        const auto p = random_set(seed, 600, Eigen::Vector2d(0.13, 0.09));
        SUBCASE("open") {
            check_equal_to_brute_force(p, open_axes(), skin);
        }
        SUBCASE("periodic x") {
            check_equal_to_brute_force(p, periodic_x_axes(), skin);
        }
        SUBCASE("large skin") {
            check_equal_to_brute_force(p, periodic_x_axes(), 3.0 * small_radius);
        }
    }
}

TEST_CASE("verlet_list: the large particle across the periodic seam") {
    const double skin = 1e-3;
    // Centre just inside either end of [0, width): its reach wraps to the other side.
    for (double x : {1e-4, 0.01, width - 1e-4, width - 0.02}) {
        CAPTURE(x);
        const auto p = random_set(7, 600, Eigen::Vector2d(x, 0.1));
        check_equal_to_brute_force(p, periodic_x_axes(), skin);
        // It has partners on both sides of the seam.
        neighbor::brute_force brute(skin);
        brute.build(p, periodic_x_axes());
        bool left = false, right = false;
        for (const auto& q : brute.pairs())
            if (q.i == 0) (p.position[q.j].x() < 0.5 * width ? left : right) = true;
        CHECK(left);
        CHECK(right);
    }
    // Open boundary: the same set, no wrap, still equal.
    check_equal_to_brute_force(random_set(7, 600, Eigen::Vector2d(1e-4, 0.1)), open_axes(), skin);
}

TEST_CASE("verlet_list: a large particle outside the small particles' bounding box") {
    check_equal_to_brute_force(random_set(11, 300, Eigen::Vector2d(-0.02, 0.1)), open_axes(), 1e-3);
    check_equal_to_brute_force(random_set(11, 300, Eigen::Vector2d(0.15, 0.22)), open_axes(), 1e-3);
    check_equal_to_brute_force(random_set(11, 300, Eigen::Vector2d(0.15, 0.22)), periodic_x_axes(), 1e-3);
}

TEST_CASE("verlet_list: few cells along the periodic axis (1 to 3)") {
    for (double length : {0.012, 0.03, 0.05}) {
        CAPTURE(length);
        periodic_axes axes;
        axes.periodic[0] = true;
        axes.length[0] = length;
        std::mt19937_64 rng(3);
        particle_set<space2> p;
        const body_model sphere;
        p.add(Eigen::Vector2d(0.5 * length, 0.05), 6.0 * small_radius, 1000.0, 1, sphere);
        for (int k = 0; k < 60; ++k)
            p.add(Eigen::Vector2d(uniform(rng, 0.0, length), uniform(rng, 0.0, 0.1)),
                  uniform(rng, 0.8, 1.2) * small_radius, 2500.0, 0, sphere);
        neighbor::verlet_list verlet(1e-3);
        neighbor::brute_force brute(1e-3);
        verlet.build(p, axes);
        brute.build(p, axes);
        REQUIRE(verlet.pairs().size() == brute.pairs().size());
        CHECK(std::equal(verlet.pairs().begin(), verlet.pairs().end(), brute.pairs().begin()));
    }
}

TEST_CASE("verlet_list equals brute_force in 3D") {
    const auto p = random_set<space3>(5, 800, Eigen::Vector3d(0.1, 0.1, 0.1));
    check_equal_to_brute_force(p, open_axes(), 1e-3);
    check_equal_to_brute_force(p, periodic_x_axes(), 1e-3);
}

TEST_CASE("verlet_list equals brute_force after motion and rebuild") {
    const double skin = 1e-3;
    for (const auto& axes : {open_axes(), periodic_x_axes()}) {
        CAPTURE(axes.periodic[0]);
        auto p = random_set(21, 500, Eigen::Vector2d(0.02, 0.1));
        std::mt19937_64 rng(99);
        for (int round = 0; round < 5; ++round) {
            // Random displacements up to 2 radii, the large particle carried across the seam.
            for (std::size_t i = 0; i < p.size(); ++i) {
                p.position[i] += Eigen::Vector2d(uniform(rng, -2.0, 2.0), uniform(rng, -2.0, 2.0)) * small_radius;
                axes.wrap(p.position[i]);
            }
            p.position[0].x() -= 0.011;
            axes.wrap(p.position[0]);
            check_equal_to_brute_force(p, axes, skin);
        }
    }
}

TEST_CASE("verlet_list: the rebuild criterion is half the skin") {
    const double skin = 1e-3;
    for (const auto& axes : {open_axes(), periodic_x_axes()}) {
        CAPTURE(axes.periodic[0]);
        auto p = random_set(31, 200, Eigen::Vector2d(0.1, 0.1));
        neighbor::verlet_list verlet(skin);
        CHECK(verlet.needs_rebuild(p, axes));  // never built
        verlet.build(p, axes);
        CHECK_FALSE(verlet.needs_rebuild(p, axes));
        const Eigen::Vector2d start = p.position[17];
        const Eigen::Vector2d direction = Eigen::Vector2d(3.0, 4.0) / 5.0;
        p.position[17] = start + 0.49 * skin * direction;
        CHECK_FALSE(verlet.needs_rebuild(p, axes));
        p.position[17] = start + 0.51 * skin * direction;
        CHECK(verlet.needs_rebuild(p, axes));
        p.position[17] = start;
        CHECK_FALSE(verlet.needs_rebuild(p, axes));
        // The large particle counts like any other.
        p.position[0].y() += 0.51 * skin;
        CHECK(verlet.needs_rebuild(p, axes));
        p.position[0].y() -= 0.51 * skin;
        // A particle count change forces a rebuild.
        p.add(Eigen::Vector2d(0.05, 0.05), small_radius, 2500.0, 0, body_model{});
        CHECK(verlet.needs_rebuild(p, axes));
    }
    // Across the periodic seam a small step is a small displacement (minimum image).
    particle_set<space2> p;
    p.add(Eigen::Vector2d(width - 1e-5, 0.1), small_radius, 2500.0, 0, body_model{});
    p.add(Eigen::Vector2d(0.1, 0.1), small_radius, 2500.0, 0, body_model{});
    neighbor::verlet_list verlet(skin);
    const auto axes = periodic_x_axes();
    verlet.build(p, axes);
    p.position[0].x() += 2e-5;  // crosses the seam by 1e-5
    axes.wrap(p.position[0]);
    CHECK(p.position[0].x() < 1e-4);
    CHECK_FALSE(verlet.needs_rebuild(p, axes));
    // In an open box the same jump is a real displacement.
    neighbor::verlet_list open_verlet(skin);
    p.position[0].x() = width - 1e-5;
    open_verlet.build(p, open_axes());
    p.position[0].x() = 1e-5;
    CHECK(open_verlet.needs_rebuild(p, open_axes()));
}

TEST_CASE("verlet_list stays complete between rebuilds") {
    // Particles move in small random steps; the list is rebuilt only when the criterion says so.
    // Before every rebuild decision, every pair that touches must already be in the list.
    const double skin = 1e-3;
    for (const auto& axes : {open_axes(), periodic_x_axes()}) {
        CAPTURE(axes.periodic[0]);
        auto p = random_set(41, 400, Eigen::Vector2d(width - 0.005, 0.1));
        std::mt19937_64 rng(5);
        std::vector<Eigen::Vector2d> velocity(p.size());
        for (auto& v : velocity) v = Eigen::Vector2d(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
        velocity[0] = Eigen::Vector2d(0.7, -0.2);  // the large particle crosses the seam
        neighbor::verlet_list verlet(skin);
        verlet.build(p, axes);
        std::size_t rebuilds = 0, missing = 0, checks = 0;
        const double step = 0.04 * skin;  // at most |v| step per move
        for (int s = 0; s < 400; ++s) {
            for (std::size_t i = 0; i < p.size(); ++i) {
                p.position[i] += velocity[i] * step;
                axes.wrap(p.position[i]);
            }
            if (verlet.needs_rebuild(p, axes)) {
                verlet.build(p, axes);
                ++rebuilds;
            }
            const auto list = verlet.pairs();
            for (const auto& q : touching(p, axes)) {
                ++checks;
                if (!std::binary_search(list.begin(), list.end(), q)) ++missing;
            }
        }
        CHECK(missing == 0);
        CHECK(checks > 1000);
        // Max speed sqrt(2) x step per move: the criterion (skin / 2) fires about every 9 moves.
        CHECK(rebuilds >= 400 / 12);
        CHECK(rebuilds <= 400 / 6);
        CHECK(verlet.build_count() == rebuilds + 1);
        if (axes.periodic[0]) CHECK(p.position[0].x() < 0.5 * width);  // the large particle wrapped
    }
}
