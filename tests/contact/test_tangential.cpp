// Tangential contact laws (viscous_coulomb, cundall_strack) through simulation::pair_force and
// whole simulations: Coulomb cap, sign, v_t with each particle's own rotation, Newton's third
// law, torque balance and angular momentum, rolling, stick and slip, the per-pair friction table
// in a running simulation, and particles held by drive::fixed.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace talus;

namespace {

using vc_model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using cs_model = contact::model<contact::hertz_viscoelastic, contact::cundall_strack>;
template <class Model, class Boundary = boundary::open, class Driver = drive::none>
using sim = simulation<space2, Model, integrate::gear<>, Boundary, Driver>;

const material glass{"glass", 5e6, 0.45, 2500};

double uniform(std::mt19937_64& rng, double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
}
Eigen::Vector2d perpendicular(const Eigen::Vector2d& n) {
    return {-n.y(), n.x()};
}

/// One contact evaluated by the simulation's own pair_force.
template <class Model>
struct pair_setup {
    typename Model::pair_parameters parameters{};
    double r1 = 0.005, r2 = 0.004, m1 = 1.3e-3, m2 = 0.7e-3;
    typename Model::pair_cache cache() const {
        return Model::make_cache({glass, glass, r1 * r2 / (r1 + r2), m1 * m2 / (m1 + m2)}, parameters);
    }
};

/// Sum over particles of x_i x F_i + tau_i: the rate of change of angular momentum about the origin.
template <class S>
double net_torque_about_origin(const S& s) {
    const auto& p = s.particles();
    double total = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) total += cross(p.position[i], p.force[i]) + p.torque[i];
    return total;
}

}  // namespace

TEST_CASE("viscous_coulomb: Coulomb cap, equality when sliding, viscous below it, sign") {
    using S = sim<vc_model>;
    pair_setup<vc_model> setup;
    setup.parameters.tangential = {10.0, 0.3};
    const auto cache = setup.cache();
    std::mt19937_64 rng(1);
    int sliding = 0, sticking = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        const double angle = uniform(rng, 0.0, 2.0 * std::numbers::pi);
        const Eigen::Vector2d n(std::cos(angle), std::sin(angle));
        const double overlap = uniform(rng, 1e-7, 2e-4);
        const Eigen::Vector2d v1(uniform(rng, -1, 1), uniform(rng, -1, 1)),
            v2(uniform(rng, -1, 1), uniform(rng, -1, 1));
        // Small slip velocities too, so both regimes occur.
        const double scale = std::pow(10.0, uniform(rng, -4.0, 0.0));
        const double w1 = uniform(rng, -100, 100) * scale, w2 = uniform(rng, -100, 100) * scale;
        const auto r =
            S::pair_force(cache, n, overlap, setup.r1, setup.r2, v1 * scale, v2 * scale, w1, w2, {}, 0.0, nullptr);
        const double fn = -r.force.dot(n);  // normal force magnitude on body 1 (pushed away from 2)
        const Eigen::Vector2d ft = r.force + fn * n;
        REQUIRE(fn >= 0.0);
        const double cap = 0.3 * fn;
        CHECK(ft.norm() <= cap * (1.0 + 1e-12));
        // The slip velocity of the contact point, as the law sees it (arms to the contact point).
        const Eigen::Vector2d t = perpendicular(n);
        const double a1 = setup.r1 - 0.5 * overlap, a2 = setup.r2 - 0.5 * overlap;
        const double slip = (v1 - v2).dot(t) * scale + w1 * a1 + w2 * a2;
        if (std::abs(slip) < 1e-300) continue;
        CHECK(ft.dot(t) * slip < 0.0);  // opposes the slip
        if (10.0 * std::abs(slip) > cap) {
            ++sliding;
            CHECK(ft.norm() == doctest::Approx(cap).epsilon(1e-12));
        } else {
            ++sticking;
            CHECK(ft.dot(t) == doctest::Approx(-10.0 * slip).epsilon(1e-9));
        }
    }
    CHECK(sliding > 100);
    CHECK(sticking > 100);
}

TEST_CASE("v_t includes each particle's own rotation with its own radius") {
    using S = sim<vc_model>;
    pair_setup<vc_model> setup;
    setup.parameters.tangential = {10.0, 0.3};
    const auto cache = setup.cache();
    const Eigen::Vector2d n(0.6, 0.8);
    const double overlap = 1e-5;
    const double a1 = setup.r1 - 0.5 * overlap, a2 = setup.r2 - 0.5 * overlap;
    // Meshed like gears (w1 a1 = -w2 a2): the contact points move together, no tangential force,
    // although the radii differ (the paper's formula with d_j in both terms would slip).
    const double w1 = 20.0, w2 = -w1 * a1 / a2;
    const auto geared = S::pair_force(cache, n, overlap, setup.r1, setup.r2, Eigen::Vector2d::Zero(),
                                      Eigen::Vector2d::Zero(), w1, w2, {}, 0.0, nullptr);
    const Eigen::Vector2d ft_geared = geared.force + (-geared.force.dot(n)) * n;
    CHECK(ft_geared.norm() < 1e-12);
    CHECK(geared.torque_first == doctest::Approx(0.0));
    // Rotation of body 1 alone: slip w1 a1 (not w1 a2), viscous regime.
    const double slow = 1e-3;
    const auto one = S::pair_force(cache, n, overlap, setup.r1, setup.r2, Eigen::Vector2d::Zero(),
                                   Eigen::Vector2d::Zero(), slow, 0.0, {}, 0.0, nullptr);
    CHECK(one.force.dot(perpendicular(n)) == doctest::Approx(-10.0 * slow * a1).epsilon(1e-12));
    // Rotation of body 2 alone: slip w2 a2 with the same sign (both spin the same way: the
    // surfaces at the contact move in opposite directions).
    const auto two = S::pair_force(cache, n, overlap, setup.r1, setup.r2, Eigen::Vector2d::Zero(),
                                   Eigen::Vector2d::Zero(), 0.0, slow, {}, 0.0, nullptr);
    CHECK(two.force.dot(perpendicular(n)) == doctest::Approx(-10.0 * slow * a2).epsilon(1e-12));
}

TEST_CASE("Newton's third law and torque balance in the force loop") {
    // Three discs of different radii in mutual contact, moving and spinning, no gravity: forces
    // sum to zero, torques about the contact arms match, and the net torque about any point
    // (sum x_i x F_i + tau_i) vanishes, for both laws.
    auto check_system = [](auto& s) {
        s.gravity().setZero();
        const body_model sphere;
        auto& p = s.particles();
        p.add(Eigen::Vector2d(0.0, 0.0), 0.005, 2500, 0, sphere, Eigen::Vector2d(0.3, -0.1));
        p.add(Eigen::Vector2d(0.0089, 0.001), 0.004, 2500, 0, sphere, Eigen::Vector2d(-0.2, 0.4));
        p.add(Eigen::Vector2d(0.004, 0.0095), 0.006, 2500, 0, sphere, Eigen::Vector2d(0.1, -0.5));
        p.angular_velocity = {40.0, -15.0, 7.0};
        s.initialize(1e-6);
        for (int step = 0; step < 20; ++step) {
            s.step();
            REQUIRE(s.touching_pairs() == 3);
            s.evaluate_forces(s.time());  // forces at the positions checked (Gear's are predicted ones)
            Eigen::Vector2d total = Eigen::Vector2d::Zero();
            double scale = 0.0;
            for (std::size_t i = 0; i < p.size(); ++i) {
                total += p.force[i];
                scale = std::max(scale, p.force[i].norm());
            }
            CHECK(total.norm() < 1e-12 * scale);
            CHECK(std::abs(net_torque_about_origin(s)) < 1e-12 * scale * 0.01);
            // About another point too (it follows from the sum of forces, checked for clarity).
            const Eigen::Vector2d o(0.3, -0.7);
            double about_o = 0.0;
            for (std::size_t i = 0; i < p.size(); ++i)
                about_o += cross(Eigen::Vector2d(p.position[i] - o), p.force[i]) + p.torque[i];
            CHECK(std::abs(about_o) < 1e-11 * scale * 0.01);
        }
    };
    pair_table<vc_model::pair_parameters> vc_table(1, {{1.5e-6}, {10.0, 0.4}});
    sim<vc_model> vc({glass}, vc_table);
    check_system(vc);
    pair_table<cs_model::pair_parameters> cs_table(1, {{1.5e-6}, {2e4, 0.5, 0.4}});
    sim<cs_model> cs({glass}, cs_table);
    check_system(cs);
}

TEST_CASE("torques: equal radii give equal torques, unequal radii, torque over arm is equal") {
    using S = sim<vc_model>;
    pair_setup<vc_model> setup;
    setup.parameters.tangential = {10.0, 0.3};
    const Eigen::Vector2d n(0.0, 1.0);
    const double overlap = 2e-5;
    setup.r2 = setup.r1;
    const auto equal = S::pair_force(setup.cache(), n, overlap, setup.r1, setup.r2, Eigen::Vector2d(0.01, 0),
                                     Eigen::Vector2d(-0.02, 0), 3.0, -1.0, {}, 0.0, nullptr);
    CHECK(equal.torque_first != 0.0);
    CHECK(equal.torque_first == doctest::Approx(equal.torque_second).epsilon(1e-14));
    setup.r2 = 0.002;
    const auto unequal = S::pair_force(setup.cache(), n, overlap, setup.r1, setup.r2, Eigen::Vector2d(0.01, 0),
                                       Eigen::Vector2d(-0.02, 0), 3.0, -1.0, {}, 0.0, nullptr);
    const double a1 = setup.r1 - 0.5 * overlap, a2 = setup.r2 - 0.5 * overlap;
    CHECK(unequal.torque_first / a1 == doctest::Approx(unequal.torque_second / a2).epsilon(1e-14));
    // The torque is the tangential force times the arm: |tau_1| = |F_t| a1.
    CHECK(std::abs(unequal.torque_first) == doctest::Approx(std::abs(unequal.force.x()) * a1).epsilon(1e-14));
}

TEST_CASE("total angular momentum is conserved in a frictional collision without gravity") {
    auto run = [](auto& s, double& relative_change, double& spin_change) {
        s.gravity().setZero();
        const body_model sphere;
        auto& p = s.particles();
        p.add(Eigen::Vector2d(0.0, 0.0), 0.005, 2500, 0, sphere, Eigen::Vector2d(1.0, 0.0));
        p.add(Eigen::Vector2d(0.02, 0.006), 0.004, 2500, 0, sphere, Eigen::Vector2d(-1.0, 0.0));
        p.angular_velocity[0] = 50.0;
        auto angular_momentum = [&p] {
            double l = 0.0;
            for (std::size_t i = 0; i < p.size(); ++i)
                l += p.mass[i] * cross(p.position[i], p.velocity[i]) + p.angular_velocity[i] / p.inverse_inertia[i];
            return l;
        };
        s.initialize(2e-7);
        const double l0 = angular_momentum();
        double worst = 0.0;
        for (int step = 0; step < 50000; ++step) {
            s.step();
            worst = std::max(worst, std::abs(angular_momentum() - l0));
        }
        REQUIRE(s.touching_pairs() == 0);  // the collision is over
        relative_change = worst / std::abs(l0);
        spin_change = std::abs(p.angular_velocity[0] - 50.0);
    };
    double change = 0.0, spin = 0.0;
    pair_table<vc_model::pair_parameters> vc_table(1, {{1.5e-6}, {10.0, 0.5}});
    sim<vc_model> vc({glass}, vc_table);
    run(vc, change, spin);
    MESSAGE("viscous_coulomb: max relative change of L " << change);
    CHECK(spin > 10.0);  // friction acted
    CHECK(change < 1e-9);
    pair_table<cs_model::pair_parameters> cs_table(1, {{1.5e-6}, {2e4, 0.0, 0.5}});
    sim<cs_model> cs({glass}, cs_table);
    run(cs, change, spin);
    MESSAGE("cundall_strack: max relative change of L " << change);
    CHECK(spin > 10.0);
    CHECK(change < 1e-9);
}

namespace {
/// A ball launched sliding along the floor, no spin; returns the final speed, spin, the
/// contact arm and the time at which slipping stopped.
struct rolling_result {
    double speed, spin, arm, slip_end, radius, inertia_ratio;
};
rolling_result roll(const body_model& body, double v0) {
    const double radius = 0.005, mu = 0.3, g = 9.81;
    pair_table<vc_model::pair_parameters> table(1, {{1e-5}, {10.0, mu}});
    sim<vc_model, boundary::box_walls> s({glass}, table, boundary::box_walls(-1.0, 1.0, 0.0));
    auto& p = s.particles();
    // Start at the static overlap m g = k d^{3/2}, so no bounce.
    const double k = 4.0 / 3.0 * effective_modulus(glass, glass) * std::sqrt(radius);
    const double mass = body.mass(radius, 2500.0);
    const double rest_overlap = std::pow(mass * g / k, 2.0 / 3.0);
    p.add(Eigen::Vector2d(0.0, radius - rest_overlap), radius, 2500, 0, body, Eigen::Vector2d(v0, 0.0));
    s.initialize(1e-6);
    rolling_result out{};
    out.slip_end = -1.0;
    while (s.time() < 0.08) {
        s.step();
        const double arm = radius - 0.5 * (radius - p.position[0].y());
        if (out.slip_end < 0 && std::abs(p.velocity[0].x() + p.angular_velocity[0] * arm) < 1e-6 * v0)
            out.slip_end = s.time();
    }
    out.speed = p.velocity[0].x();
    out.spin = p.angular_velocity[0];
    out.arm = radius - 0.5 * (radius - p.position[0].y());
    out.radius = radius;
    out.inertia_ratio = 1.0 / (p.inverse_inertia[0] * p.mass[0] * out.arm * out.arm);
    return out;
}
}  // namespace

TEST_CASE("viscous_coulomb: a ball sliding on the floor ends rolling at 5/7 v0") {
    const double v0 = 0.5, mu = 0.3, g = 9.81;
    SUBCASE("sphere: v = 5/7 v0") {
        const auto r = roll(body_model{}, v0);
        MESSAGE("sphere: v/v0 = " << r.speed / v0 << ", slip ends at " << r.slip_end << " s");
        // Angular momentum about the contact line: v = v0 / (1 + I / (m a^2)), a the contact arm.
        CHECK(r.speed == doctest::Approx(v0 / (1.0 + r.inertia_ratio)).epsilon(1e-6));
        CHECK(r.speed / v0 == doctest::Approx(5.0 / 7.0).epsilon(2e-3));                  // a = r (1 - 1e-3)
        CHECK(r.speed + r.spin * r.arm == doctest::Approx(0.0).epsilon(1e-9).scale(v0));  // rolling
        // Slipping lasts t = (v0 - v) / (mu g) at the Coulomb deceleration.
        CHECK(r.slip_end == doctest::Approx((v0 - r.speed) / (mu * g)).epsilon(0.02));
    }
    SUBCASE("true disc: v = 2/3 v0") {
        body_model disc;
        disc.shape = body::disc;
        const auto r = roll(disc, v0);
        CHECK(r.speed == doctest::Approx(v0 / (1.0 + r.inertia_ratio)).epsilon(1e-6));
        CHECK(r.speed / v0 == doctest::Approx(2.0 / 3.0).epsilon(2e-3));
    }
}

TEST_CASE("cundall_strack: history of the spring, stick below the cap, slip on it") {
    using S = sim<cs_model>;
    pair_setup<cs_model> setup;
    setup.parameters.tangential = {2e4, 0.0, 0.3};
    const auto cache = setup.cache();
    const Eigen::Vector2d n(0.0, 1.0);
    const double overlap = 5e-5, dt = 1e-6;
    const Eigen::Vector2d v1(0.05, 0.0);  // steady tangential slip 0.05 m/s
    contact::cundall_strack::history<Eigen::Vector2d> h{}, next{};
    const double fn = contact::hertz_viscoelastic::force(cache.normal, overlap, 0.0);
    bool slid = false;
    for (int step = 1; step <= 400; ++step) {
        const auto r =
            S::pair_force(cache, n, overlap, setup.r1, setup.r2, v1, Eigen::Vector2d::Zero(), 0.0, 0.0, h, dt, &next);
        const double ft = r.force.x();
        const double stretch = 0.05 * dt * step;
        if (2e4 * stretch <= 0.3 * fn) {  // stick: elastic spring, F = -k xi
            CHECK(ft == doctest::Approx(-2e4 * stretch).epsilon(1e-9));
            CHECK(next.stretch.x() == doctest::Approx(stretch).epsilon(1e-9));
        } else {  // slip: on the cap, the stretch held at mu F_n / k
            slid = true;
            CHECK(ft == doctest::Approx(-0.3 * fn).epsilon(1e-12));
            CHECK(next.stretch.x() == doctest::Approx(0.3 * fn / 2e4).epsilon(1e-12));
        }
        CHECK(std::abs(r.force.y() + fn) < 1e-12 * fn);  // normal part unchanged
        h = next;
    }
    CHECK(slid);
    // Reversing the slip unloads the spring elastically from the cap.
    const auto back =
        S::pair_force(cache, n, overlap, setup.r1, setup.r2, -v1, Eigen::Vector2d::Zero(), 0.0, 0.0, h, dt, &next);
    CHECK(back.force.x() == doctest::Approx(-2e4 * (0.3 * fn / 2e4 - 0.05 * dt)).epsilon(1e-9));
    // A rotated contact normal carries the stretch into the new tangent plane at the same length.
    h.stretch = Eigen::Vector2d(3e-7, 0.0);  // below the cap
    const Eigen::Vector2d tilted(std::sin(0.1), std::cos(0.1));
    S::pair_force(cache, tilted, overlap, setup.r1, setup.r2, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.0,
                  0.0, h, dt, &next);
    CHECK(next.stretch.norm() == doctest::Approx(3e-7).epsilon(1e-12));
    CHECK(std::abs(next.stretch.dot(tilted)) < 1e-18);
}

namespace {
/// A non-rotating disc (huge inertia) resting on the floor under gravity tilted by theta
/// (tan theta against mu). Returns the final velocity along the floor and the displacement.
template <class Model>
std::pair<double, double> on_incline(const typename Model::pair_parameters& pp, double tan_theta, double t_end) {
    const double radius = 0.005, g = 9.81;
    const double theta = std::atan(tan_theta);
    sim<Model, boundary::box_walls> s({glass}, pair_table<typename Model::pair_parameters>(1, pp),
                                      boundary::box_walls(-1.0, 1.0, 0.0));
    s.gravity() = Eigen::Vector2d(g * std::sin(theta), -g * std::cos(theta));
    const double mass = body_model{}.mass(radius, 2500.0);
    const double k = 4.0 / 3.0 * effective_modulus(glass, glass) * std::sqrt(radius);
    const double rest_overlap = std::pow(mass * g * std::cos(theta) / k, 2.0 / 3.0);
    s.particles().add(Eigen::Vector2d(0.0, radius - rest_overlap), radius, mass, 1e6, 0);
    s.initialize(1e-6);
    s.run(static_cast<std::uint64_t>(std::lround(t_end / 1e-6)));
    return {s.particles().velocity[0].x(), s.particles().position[0].x()};
}
}  // namespace

TEST_CASE("stick and slip on an incline: cundall_strack sticks, viscous_coulomb creeps") {
    const double g = 9.81, radius = 0.005, mass = body_model{}.mass(radius, 2500.0), mu = 0.3;
    const double kt = 2e4;
    cs_model::pair_parameters cs{{1e-4}, {kt, 2.0 * 0.7 * std::sqrt(kt * mass), mu}};  // damping ratio 0.7
    SUBCASE("cundall_strack, tan theta = 0.2 < mu: sticks at the spring's equilibrium") {
        const auto [v, x] = on_incline<cs_model>(cs, 0.2, 0.05);
        const double sin_theta = 0.2 / std::sqrt(1.04);
        CHECK(std::abs(v) < 1e-9);
        CHECK(x == doctest::Approx(mass * g * sin_theta / kt).epsilon(1e-3));
    }
    SUBCASE("cundall_strack, tan theta = 0.5 > mu: slides at g (sin - mu cos)") {
        const double t_end = 0.05;
        const auto [v, x] = on_incline<cs_model>(cs, 0.5, t_end);
        const double theta = std::atan(0.5);
        const double a = g * (std::sin(theta) - mu * std::cos(theta));
        CHECK(v == doctest::Approx(a * t_end).epsilon(2e-3));
        CHECK(x == doctest::Approx(0.5 * a * t_end * t_end).epsilon(5e-3));
    }
    SUBCASE("viscous_coulomb, tan theta = 0.2 < mu: no static friction, creeps at m g sin / gamma_t") {
        const double gamma_t = 10.0;
        const auto [v, x] = on_incline<vc_model>({{1e-4}, {gamma_t, mu}}, 0.2, 0.05);
        CHECK(v == doctest::Approx(mass * g * (0.2 / std::sqrt(1.04)) / gamma_t).epsilon(1e-6));
        CHECK(x > 0.0);
    }
}

TEST_CASE("cundall_strack: pair history is kept across neighbour-list rebuilds") {
    // A non-rotating disc sticks on top of a fixed boulder under tilted gravity; the list's skin
    // is so small that loading the spring forces many rebuilds. The stretch must survive them.
    using S = simulation<space2, cs_model, integrate::gear<>, boundary::open, drive::fixed>;
    const double g = 9.81, radius = 0.005, boulder = 0.03, kt = 2e4, tan_theta = 0.2;
    const double theta = std::atan(tan_theta);
    const double mass = body_model{}.mass(radius, 2500.0);
    cs_model::pair_parameters cs{{1e-4}, {kt, 2.0 * 0.7 * std::sqrt(kt * mass), 0.3}};
    S s({glass}, pair_table<cs_model::pair_parameters>(1, cs), {}, drive::fixed({0}), neighbor::verlet_list(1e-9));
    s.gravity() = Eigen::Vector2d(g * std::sin(theta), -g * std::cos(theta));
    const double k = 4.0 / 3.0 * effective_modulus(glass, glass) * std::sqrt(radius * boulder / (radius + boulder));
    const double rest_overlap = std::pow(mass * g * std::cos(theta) / k, 2.0 / 3.0);
    s.particles().add(Eigen::Vector2d(0.0, 0.0), boulder, 1.0, 1.0, 0);
    s.particles().add(Eigen::Vector2d(0.0, boulder + radius - rest_overlap), radius, mass, 1e6, 0);
    s.initialize(1e-6);
    s.run(50000);
    const auto& p = s.particles();
    CHECK(s.neighbors().build_count() > 10);
    CHECK(p.position[0] == Eigen::Vector2d(0.0, 0.0));  // the fixed boulder stayed put
    CHECK(p.velocity[0] == Eigen::Vector2d(0.0, 0.0));
    CHECK(p.velocity[1].norm() < 1e-8);
    REQUIRE(s.contact_history().size() == 1);
    const double stretch = s.contact_history()[0].stretch.norm();
    CHECK(stretch == doctest::Approx(mass * g * std::sin(theta) / kt).epsilon(2e-3));
    CHECK(p.position[1].x() == doctest::Approx(stretch).epsilon(2e-3));
    // Newton's third law with a fixed partner: the contact force on the boulder balances the disc's.
    const Eigen::Vector2d on_disc = p.force[1] - mass * s.gravity();
    const Eigen::Vector2d on_boulder = p.force[0] - 1.0 * s.gravity();
    CHECK((on_disc + on_boulder).norm() < 1e-12 * on_disc.norm());
}

namespace {
/// A sphere (inertia 2/5 m r^2) launched sliding along the floor at v0 without spin, starting
/// at its static overlap. Materials: 0 "bed" (the floor is bed too), 1 "intruder" (same E and
/// nu, lighter). The friction table: bed-bed 0.3, intruder-bed 0.4, intruder-intruder 0.1, so
/// only a lookup of the (disc, wall) entry gives 0.4 for the intruder. Returns the deceleration
/// between 5 and 25 ms, while it still slides (slip ends at 2 v0 / (7 mu g) = 36 ms for mu = 0.4).
struct sliding_result {
    double deceleration, slip_velocity_at_end;
};
sliding_result slide_on_floor(std::uint16_t disc_material, double v0) {
    const double radius = 0.005, g = 9.81, t1 = 0.005, t2 = 0.025;
    material intruder = glass;
    intruder.name = "intruder";
    intruder.density = 1000.0;
    const std::vector<material> materials{glass, intruder};
    pair_table<vc_model::pair_parameters> table(2);
    table.set(0, 0, {{1e-5}, {10.0, 0.3}});
    table.set(1, 0, {{1e-5}, {10.0, 0.4}});
    table.set(1, 1, {{1e-5}, {10.0, 0.1}});
    sim<vc_model, boundary::box_walls> s(materials, table, boundary::box_walls(-1.0, 1.0, 0.0, 0));
    const double density = materials[disc_material].density;
    const double mass = body_model{}.mass(radius, density);
    const double k = 4.0 / 3.0 * effective_modulus(materials[disc_material], glass) * std::sqrt(radius);
    const double rest_overlap = std::pow(mass * g / k, 2.0 / 3.0);
    auto& p = s.particles();
    p.add(Eigen::Vector2d(0.0, radius - rest_overlap), radius, density, disc_material, body_model{},
          Eigen::Vector2d(v0, 0.0));
    s.initialize(1e-6);
    s.run(static_cast<std::uint64_t>(std::lround(t1 / 1e-6)));
    const double v1 = p.velocity[0].x();
    s.run(static_cast<std::uint64_t>(std::lround((t2 - t1) / 1e-6)));
    const double arm = radius - 0.5 * (radius - p.position[0].y());
    return {(v1 - p.velocity[0].x()) / (t2 - t1), p.velocity[0].x() + p.angular_velocity[0] * arm};
}
}  // namespace

TEST_CASE("per-pair friction acts in a simulation: a sliding sphere decelerates at mu g of its pair") {
    // While the contact point slips, the viscous force gamma_t v_t (~5 N) exceeds the Coulomb cap
    // mu m g (~1e-2 N), so F_t = mu F_n with F_n = m g (started at the static overlap): the
    // deceleration is mu g. Measured within 6e-12 relative for both pairs; tolerance 1e-8 (the
    // other table entries, 0.1 and 0.3 or 0.4, are 25 % or more away).
    const double g = 9.81, v0 = 0.5;
    struct case_t {
        const char* name;
        std::uint16_t material;
        double mu;
    };
    for (const auto& c :
         {case_t{"bed disc on the bed floor", 0, 0.3}, case_t{"intruder disc on the bed floor", 1, 0.4}}) {
        const std::string name = c.name;
        CAPTURE(name);
        const auto r = slide_on_floor(c.material, v0);
        MESSAGE(name << ": deceleration / (mu g) - 1 = " << r.deceleration / (c.mu * g) - 1.0);
        CHECK(r.slip_velocity_at_end > 0.1);  // still sliding at the end of the window
        CHECK(r.deceleration == doctest::Approx(c.mu * g).epsilon(1e-8));
    }
}

namespace {
/// A disc falls obliquely onto a boulder held by drive::fixed (gravity on, friction 0.5), so
/// forces and a torque act on the boulder. Returns the largest change of the boulder's position
/// and angle and the largest of its velocity and angular velocity over every step, and the
/// largest contact force and torque it felt.
template <class Integrator>
std::array<double, 4> fixed_boulder_run() {
    using S = simulation<space2, vc_model, Integrator, boundary::open, drive::fixed>;
    S s({glass}, pair_table<vc_model::pair_parameters>(1, {{1e-5}, {10.0, 0.5}}), {}, drive::fixed({0}));
    const Eigen::Vector2d home(0.0123, -0.0456);
    s.particles().add(home, 0.03, 2500.0, 0, body_model{});
    s.particles().add(home + Eigen::Vector2d(0.01, 0.0352), 0.005, 2500.0, 0, body_model{}, Eigen::Vector2d(0.3, -0.5));
    s.initialize(1e-6);
    const auto& p = s.particles();
    double moved = 0.0, speed = 0.0, force = 0.0, torque = 0.0;
    for (int n = 0; n < 20000; ++n) {
        s.step();
        moved = std::max({moved, (p.position[0] - home).norm(), std::abs(p.angle[0])});
        speed = std::max({speed, p.velocity[0].norm(), std::abs(p.angular_velocity[0])});
        force = std::max(force, (p.force[0] - p.mass[0] * s.gravity()).norm());
        torque = std::max(torque, std::abs(p.torque[0]));
    }
    return {moved, speed, force, torque};
}
}  // namespace

TEST_CASE_TEMPLATE("drive::fixed: the fixed particle's position and velocity never change", Integrator,
                   integrate::gear<>, integrate::odeint_rk4, integrate::odeint_velocity_verlet) {
    const auto [moved, speed, force, torque] = fixed_boulder_run<Integrator>();
    MESSAGE(Integrator::name() << ": max contact force " << force << " N, torque " << torque << " N m on the boulder");
    CHECK(force > 0.1);    // the impact pushed it
    CHECK(torque > 1e-4);  // and friction twisted it
    CHECK(moved == 0.0);   // exactly where it was bound
    CHECK(speed == 0.0);
}
