// integrate::verlet_implicit_friction (velocity Verlet, backward-Euler viscous-Coulomb friction)
// against a converged reference (Gear at 1e-7 s) on frictional collisions at the production step
// 2e-5 s: disc-disc, disc-wall and intruder-disc, head-on and oblique; the exact Coulomb cap; the
// stiff spin mode Gear cannot take; rest; checkpoints; threads. Derivation: docs/model.md,
// "Implicit friction".

#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace talus;
using vec = Eigen::Vector2d;

namespace {

const material glass{"glass", 5e6, 0.45, 2500.0};
const material hollow{"hollow glass", 5e6, 0.45, 1000.0};
using paper_model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
constexpr double production_dt = 2e-5;
constexpr double reference_dt = 1e-7;

pair_table<paper_model::pair_parameters> paper_table() {
    pair_table<paper_model::pair_parameters> table(2, {{1.5e-6}, {10.0, 0.3}});
    table.set(0, 1, {{1.5e-6}, {10.0, 0.4}});
    return table;
}

/// What a frictional collision gives: normal and tangential restitution of the contact point's
/// velocity, in the centre-line frame at separation; contact time; spins after.
struct frictional_outcome {
    double normal_restitution;
    double tangential_restitution;
    double contact_time;
    double spin_first;
    double spin_second;
};

enum class partner { disc, wall, intruder };

/// Body 1 (a bed disc, r = 5 mm) hits body 2 (another disc, the floor, or a 6 cm intruder) at
/// `speed`, `angle` from the normal, body 2 at rest (a wall: fixed). Contact starts when the
/// overlap turns positive and ends when d + a d_dot turns negative (linear interpolation).
template <class Integrator>
frictional_outcome collide(partner other, double speed, double angle, double dt, double spin = 0.0) {
    const body_model sphere;
    const double r1 = 0.005, r2 = other == partner::intruder ? 0.03 : 0.005;
    const double a = 1.5e-6;
    const double vn = speed * std::cos(angle), vt = speed * std::sin(angle);
    const auto run = [&](auto sim) {
        sim.gravity().setZero();
        const double gap = 20.0 * speed * dt + 1e-6;
        if (other == partner::wall) {
            sim.particles().add(vec(0.0, r1 + gap), r1, 2500.0, 0, sphere, vec(vt, -vn));
        } else {
            // Backed off along its velocity from the touching position: first contact along x.
            const double lead = gap / speed;
            sim.particles().add(vec(-lead * vn, -lead * vt), r1, 2500.0, 0, sphere, vec(vn, vt));
            sim.particles().add(vec(r1 + r2, 0.0), r2, other == partner::intruder ? 1000.0 : 2500.0,
                                other == partner::intruder ? 1 : 0, sphere, vec(0.0, 0.0));
        }
        sim.particles().angular_velocity[0] = spin;
        sim.initialize(dt);
        const auto& p = sim.particles();
        // Normal from 1 to 2, overlap, and the contact point's velocity of 1 relative to 2.
        const auto frame = [&](double& overlap, vec& n, vec& v_rel) {
            if (other == partner::wall) {
                n = vec(0.0, -1.0);
                overlap = r1 - p.position[0].y();
                v_rel = p.velocity[0] + p.angular_velocity[0] * (r1 - 0.5 * overlap) * vec(-n.y(), n.x());
                return;
            }
            const vec d = p.position[1] - p.position[0];
            n = d.normalized();
            overlap = r1 + r2 - d.norm();
            const double s =
                p.angular_velocity[0] * (r1 - 0.5 * overlap) + p.angular_velocity[1] * (r2 - 0.5 * overlap);
            v_rel = p.velocity[0] - p.velocity[1] + s * vec(-n.y(), n.x());
        };
        double overlap;
        vec n, v_rel, n_end = vec::Zero();
        frame(overlap, n, v_rel);
        double start = -1.0, end = -1.0;
        for (long step = 0; step < 10000000; ++step) {
            const double t0 = sim.time(), d0 = overlap, g0 = overlap + a * v_rel.dot(n);
            const vec n0 = n;
            sim.step();
            frame(overlap, n, v_rel);
            if (start < 0.0 && overlap > 0.0) start = t0 + dt * (-d0) / (overlap - d0);
            if (start < 0.0) continue;
            const double g1 = overlap + a * v_rel.dot(n);
            if (end < 0.0 && g0 > 0.0 && g1 <= 0.0) {
                const double fraction = g0 / (g0 - g1);  // the centre line at separation, interpolated
                end = t0 + dt * fraction;
                n_end = (n0 + fraction * (n - n0)).normalized();
            }
            if (end >= 0.0 && overlap < 0.0) break;
        }
        if (end < 0.0 || overlap >= 0.0) throw std::runtime_error("the collision did not end");
        const vec t(-n_end.y(), n_end.x());
        const double w2 = other == partner::wall ? 0.0 : p.angular_velocity[1];
        // The incoming slip along t includes the initial spin: v_t + spin r1 (frames agree at
        // first contact up to the tiny rotation of the centre line, which both runs share).
        const double slip_in = vt + spin * r1 * (other == partner::wall ? -1.0 : 1.0);
        const double slip_sign = other == partner::wall ? -1.0 : 1.0;  // the wall's t is (1, 0): -x in body 1's frame
        return frictional_outcome{-v_rel.dot(n_end) / vn, slip_in != 0.0 ? -slip_sign * v_rel.dot(t) / slip_in : 0.0,
                                  end - start, p.angular_velocity[0], w2};
    };
    if (other == partner::wall)
        return run(simulation<space2, paper_model, Integrator, boundary::box_walls, drive::none>(
            {glass, hollow}, paper_table(), boundary::box_walls(-1.0, 1.0, 0.0, 0)));
    return run(
        simulation<space2, paper_model, Integrator, boundary::open, drive::none>({glass, hollow}, paper_table()));
}

doctest::Approx approx(double value, double relative) {
    return doctest::Approx(value).epsilon(relative).scale(0.0);
}

std::string describe(const frictional_outcome& o) {
    char text[160];
    std::snprintf(text, sizeof text, "e %.6f, beta %.6f, t_c %.6e s, spins %.5g %.5g rad/s", o.normal_restitution,
                  o.tangential_restitution, o.contact_time, o.spin_first, o.spin_second);
    return text;
}

}  // namespace

namespace {

/// Collisions at dt against Gear at 1e-7 s, impacts up to `fastest` m/s; beta's tolerance
/// `beta_tolerance` at 4 m/s (the residual slip of a sticking contact converges at first order).
void check_collisions(double dt, double fastest, double beta_tolerance_fast) {
    struct impact {
        partner other;
        double speed, angle, spin;
        const char* what;
    };
    const double degree = std::numbers::pi / 180.0;
    const impact cases[] = {
        {partner::disc, 1.0, 0.0, 0.0, "disc-disc head-on, 1 m/s"},
        {partner::disc, 1.0, 20 * degree, 0.0, "disc-disc 20 deg, 1 m/s"},
        {partner::disc, 1.0, 60 * degree, 0.0, "disc-disc 60 deg, 1 m/s"},
        {partner::disc, 0.3, 0.0, 200.0, "disc-disc head-on, spin 200 rad/s, 0.3 m/s (slides)"},
        {partner::disc, 4.0, 0.0, 0.0, "disc-disc head-on, 4 m/s"},
        {partner::disc, 4.0, 45 * degree, 0.0, "disc-disc 45 deg, 4 m/s"},
        {partner::wall, 1.0, 0.0, 0.0, "disc-floor head-on, 1 m/s"},
        {partner::wall, 1.0, 30 * degree, 0.0, "disc-floor 30 deg, 1 m/s"},
        {partner::wall, 2.0, 70 * degree, 0.0, "disc-floor 70 deg, 2 m/s (slides)"},
        {partner::wall, 4.0, 30 * degree, 0.0, "disc-floor 30 deg, 4 m/s"},
        {partner::intruder, 1.0, 0.0, 0.0, "disc-intruder head-on, 1 m/s"},
        {partner::intruder, 1.0, 40 * degree, 0.0, "disc-intruder 40 deg, 1 m/s"},
        {partner::intruder, 4.0, 20 * degree, 0.0, "disc-intruder 20 deg, 4 m/s"},
        {partner::intruder, 4.0, 60 * degree, 0.0, "disc-intruder 60 deg, 4 m/s"},
    };
    for (const auto& c : cases) {
        if (c.speed > fastest) continue;
        CAPTURE(c.what);
        const auto reference = collide<integrate::gear<>>(c.other, c.speed, c.angle, reference_dt, c.spin);
        const auto fast = collide<integrate::verlet_implicit_friction>(c.other, c.speed, c.angle, dt, c.spin);
        MESSAGE(c.what, ": reference ", describe(reference), "; verlet_implicit_friction ", describe(fast));
        CHECK(std::abs(fast.normal_restitution - reference.normal_restitution) < 1e-3);
        CHECK(std::abs(fast.tangential_restitution - reference.tangential_restitution) <
              (c.speed > 2.0 ? beta_tolerance_fast : 1e-3));
        CHECK(fast.contact_time == approx(reference.contact_time, 0.01));
        // Spins within 1 % (head-on without spin: zero in both, to rounding).
        CHECK(std::abs(fast.spin_first - reference.spin_first) <= 0.01 * std::abs(reference.spin_first) + 1e-9);
        CHECK(std::abs(fast.spin_second - reference.spin_second) <= 0.01 * std::abs(reference.spin_second) + 1e-9);
    }
}

}  // namespace

TEST_CASE(
    "verlet_implicit_friction at 1e-5 s (its step above 2 m/s): frictional collisions up to 4 m/s match Gear at 1e-7 s") {
    // e within 1e-3, contact time and spins within 1 %; tangential restitution within 1e-3 up to
    // 2 m/s and 1.5e-3 at 4 m/s (measured: at most 1.2e-3 there, docs/model.md).
    check_collisions(1e-5, 4.0, 1.5e-3);
}

TEST_CASE(
    "verlet_implicit_friction at 2e-5 s (its step up to 2 m/s): frictional collisions up to 2 m/s match Gear at 1e-7 s within 1e-3") {
    check_collisions(2e-5, 2.0, 1e-3);
}

TEST_CASE("verlet_implicit_friction: a sliding contact's force is exactly mu F_n") {
    // A disc set down sliding on the floor (no spin): its contact slides until friction has
    // brought the slip to the viscous branch; while it slides |F_t| = mu F_n to rounding.
    using model = paper_model;
    simulation<space2, model, integrate::verlet_implicit_friction, boundary::box_walls, drive::none> sim(
        {glass, hollow}, paper_table(), boundary::box_walls(-1.0, 1.0, 0.0, 0));
    const body_model sphere;
    const double r = 0.005;
    sim.particles().add(vec(0.0, r - 2e-5), r, 2500.0, 0, sphere, vec(1.0, 0.0));
    sim.initialize(1e-5);
    int sliding_steps = 0;
    for (int step = 0; step < 4000; ++step) {
        sim.step();
        const auto frames = sim.contact_frames();
        REQUIRE(frames.size() == 1);
        const double fn = frames[0].normal_force, ft = std::abs(sim.particles().force[0].x());
        const double slip = sim.particles().velocity[0].x() + sim.particles().angular_velocity[0] * frames[0].arm_i;
        if (slip * 10.0 > 0.3 * fn * 1.001) {  // gamma |v_t| above the cap: sliding
            ++sliding_steps;
            CHECK(ft == approx(0.3 * fn, 1e-12));
        }
    }
    MESSAGE("sliding steps: ", sliding_steps);
    CHECK(sliding_steps > 100);  // slides ~ v / (3.5 mu g) = 97 ms, the first 40 ms checked
}

namespace {

/// The packing of tests/integrate/test_gear.cpp's spin-instability case: its mean rotational energy per
/// disc after 0.05 s at dt.
template <class Integrator>
double rotational_energy_per_disc(double dt, double duration) {
    const auto b = intruder::load_bed(std::string(TALUS_SOURCE_DIR) + "/docs/figures/science/bed600.data");
    intruder::constants ph;
    using S = intruder::undriven_t<intruder::intruder_simulation<intruder::paper_contact, Integrator>>;
    auto sim = intruder::make_simulation<S>(ph, b.width);
    sim.particles() = b.particles;
    sim.initialize(dt);
    sim.run(static_cast<std::uint64_t>(std::llround(duration / dt)));
    double rotational = 0.0, translational = 0.0;
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        rotational += 0.5 * p.angular_velocity[i] * p.angular_velocity[i] / p.inverse_inertia[i];
        translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    }
    MESSAGE(Integrator::name(), " dt ", dt, ": per disc after ", duration, " s: translational ",
            translational / static_cast<double>(p.size()), " J, rotational ",
            rotational / static_cast<double>(p.size()), " J");
    CHECK(translational / static_cast<double>(p.size()) < 1e-15);
    return rotational / static_cast<double>(p.size());
}

}  // namespace

TEST_CASE("verlet_implicit_friction: the settled 600-disc bed stays at rest at 1e-5 and 2e-5 s (no spin chatter)") {
    // Gear chatters at the paper's 1e-6 s in this bed (4e-13 J per disc, integrate/test_gear.cpp); the
    // implicit friction is stable at 20 times that step and keeps the paper's rest criterion.
    CHECK(rotational_energy_per_disc<integrate::verlet_implicit_friction>(1e-5, 0.3) < 1e-15);
    CHECK(rotational_energy_per_disc<integrate::verlet_implicit_friction>(2e-5, 0.3) < 1e-15);
}

TEST_CASE("verlet_implicit_friction: the driven small bed gives the same bits on 1, 2 and 3 threads") {
    const auto b = intruder::load_bed(std::string(TALUS_SOURCE_DIR) + "/docs/figures/science/bed600.data");
    intruder::constants ph;
    intruder::run_settings spec;
    spec.amplitude = 1.0, spec.frequency = 5.0, spec.dt = 1e-5;
    std::vector<std::vector<double>> states;
    for (int threads : {1, 2, 3}) {
        spec.threads = threads;
        auto sim = intruder::make_driven_simulation<intruder::implicit_friction_simulation>(ph, b, spec);
        sim.run(2000);
        const auto& p = sim.particles();
        std::vector<double> state;
        for (std::size_t i = 0; i < p.size(); ++i)
            state.insert(state.end(), {p.position[i].x(), p.position[i].y(), p.velocity[i].x(), p.velocity[i].y(),
                                       p.angle[i], p.angular_velocity[i], p.force[i].x(), p.force[i].y(), p.torque[i]});
        states.push_back(std::move(state));
        CHECK(sim.integrator().statistics().unconverged_steps == 0);
    }
    CHECK(std::memcmp(states[0].data(), states[1].data(), states[0].size() * sizeof(double)) == 0);
    CHECK(std::memcmp(states[0].data(), states[2].data(), states[0].size() * sizeof(double)) == 0);
}

TEST_CASE("exp_of_negative: within 2 ulp of std::exp from 0 to 745") {
    double worst = 0.0;
    for (double a = 0.0; a < 745.0; a = a * 1.01 + 1e-6) {
        const double exact = std::exp(-a), ours = exp_of_negative(a);
        if (exact == 0.0) {
            CHECK(ours < 1e-320);
            continue;
        }
        worst = std::max(worst, std::abs(ours - exact) / (std::nextafter(exact, 1.0) - exact));
    }
    MESSAGE("largest error: ", worst, " ulp");
    CHECK(worst <= 2.0);
    CHECK(exp_of_negative(0.0) == 1.0);
    CHECK(exp_of_negative(800.0) <= 5e-324);  // the smallest subnormal (std::exp: 0 beyond 745.13)
}
