// Convergence of the integrators.
// 1. integrate::gear alone on a mock DemSystem: one particle, F = -k x - c v (exact solution
//    known), global error at a fixed final time for a sequence of dt, order from a log-log fit,
//    for both corrector coefficient sets, with and without the velocity-dependent force.
// 2. Gear, odeint_rk4 and odeint_velocity_verlet on the same small DEM system agree as dt shrinks.
// 3. prescribed_velocity: the driven dof follows the profile exactly, the others stay free.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <iomanip>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace talus;

namespace {

/// Damped harmonic oscillator m x'' = -k x - c x' on every degree of freedom (translation and
/// rotation have their own constants), with the exact solution.
struct oscillator {
    double omega0;  ///< undamped angular frequency [1/s]
    double gamma;   ///< c / (2 m) [1/s]
    double x0, v0;

    double omega_d() const { return std::sqrt(omega0 * omega0 - gamma * gamma); }
    /// d^k x / dt^k at t for k = 0..5: x = e^{-gamma t} (A cos wd t + B sin wd t) = Re(C e^{s t}).
    std::array<double, 6> derivatives(double t) const {
        const double wd = omega_d();
        const double A = x0, B = (v0 + gamma * x0) / wd;
        // x = Re(C e^{s t}) with s = -gamma + i wd, C = A - i B.
        std::array<double, 6> out{};
        double sr = 1.0, si = 0.0;  // s^k
        const double e = std::exp(-gamma * t);
        const double c = std::cos(wd * t), s = std::sin(wd * t);
        // C e^{i wd t} = (A - iB)(c + i s) = (A c + B s) + i (A s - B c)
        const double zr = A * c + B * s, zi = A * s - B * c;
        for (int k = 0; k < 6; ++k) {
            out[k] = e * (sr * zr - si * zi);
            const double nr = sr * -gamma - si * wd, ni = sr * wd + si * -gamma;
            sr = nr;
            si = ni;
        }
        return out;
    }
};

/// The smallest DemSystem: one particle whose x and rotation are damped oscillators, y free.
struct oscillator_system {
    using space_type = space2;
    particle_set<space2> p;
    oscillator translation;
    oscillator rotation;
    drive::none no_driver;
    int force_evaluations = 0;
    int committed_steps = 0;

    oscillator_system(oscillator tr, oscillator rot) : translation(tr), rotation(rot) {
        p.add(Eigen::Vector2d(tr.x0, 0.0), 0.5, 2.0, 3.0, 0, Eigen::Vector2d(tr.v0, 0.0));
        p.angle[0] = rot.x0;
        p.angular_velocity[0] = rot.v0;
    }
    particle_set<space2>& particles() { return p; }
    void evaluate_forces(double) {
        ++force_evaluations;
        const double m = p.mass[0], inertia = 1.0 / p.inverse_inertia[0];
        const double k = m * translation.omega0 * translation.omega0, c = 2.0 * m * translation.gamma;
        p.force[0] = Eigen::Vector2d(-k * p.position[0].x() - c * p.velocity[0].x(), 0.0);
        const double kr = inertia * rotation.omega0 * rotation.omega0, cr = 2.0 * inertia * rotation.gamma;
        p.torque[0] = -kr * p.angle[0] - cr * p.angular_velocity[0];
    }
    void end_step(double) { ++committed_steps; }
    const drive::none& driver() const { return no_driver; }
    periodic_axes periodicity() const { return {}; }
};

/// Least-squares slope of log(error) against log(dt).
double fitted_order(const std::vector<double>& dt, const std::vector<double>& error) {
    const std::size_t n = dt.size();
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = std::log(dt[i]), y = std::log(error[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct convergence {
    std::vector<double> dt, error;
    double order() const { return fitted_order(dt, error); }
    std::string table() const {
        std::ostringstream s;
        s << std::scientific << std::setprecision(3);
        for (std::size_t i = 0; i < dt.size(); ++i) s << "  dt=" << dt[i] << " error=" << error[i] << "\n";
        return s.str();
    }
};

/// Global error (max over x, v, angle, angular velocity, relative to the amplitude) at t_end.
/// `exact_start`: prime r3..r5 from the exact solution instead of Gear's zero start.
template <class Gear>
convergence gear_convergence(oscillator tr, oscillator rot, bool exact_start, double t_end,
                             const std::vector<int>& step_counts) {
    convergence out;
    for (int n : step_counts) {
        const double dt = t_end / n;
        oscillator_system sys(tr, rot);
        Gear gear;
        gear.initialize(sys, 0.0, dt);
        if (exact_start) {
            constexpr int D = space2::dof;
            const auto dx = tr.derivatives(0.0), dr = rot.derivatives(0.0);
            double factor = 1.0;
            for (int k = 0; k < 6; ++k) {
                gear.state()[k * D + 0] = dx[k] * factor;
                gear.state()[k * D + 2] = dr[k] * factor;
                factor *= dt / (k + 1);
            }
        }
        for (int s = 0; s < n; ++s) gear.step(sys, s * dt, dt);
        const auto ex = tr.derivatives(t_end), er = rot.derivatives(t_end);
        const double scale_x = std::hypot(tr.x0, tr.v0 / tr.omega0);
        const double scale_r = std::hypot(rot.x0, rot.v0 / rot.omega0);
        double err = std::abs(sys.p.position[0].x() - ex[0]) / scale_x;
        err = std::max(err, std::abs(sys.p.velocity[0].x() - ex[1]) / (scale_x * tr.omega0));
        err = std::max(err, std::abs(sys.p.angle[0] - er[0]) / scale_r);
        err = std::max(err, std::abs(sys.p.angular_velocity[0] - er[1]) / (scale_r * rot.omega0));
        out.dt.push_back(dt);
        out.error.push_back(err);
    }
    return out;
}

constexpr double two_pi = 2.0 * std::numbers::pi;

}  // namespace

static_assert(integrate::integrator<integrate::gear<>>);
static_assert(integrate::integrator<integrate::gear<integrate::gear_position_only>>);

TEST_CASE("gear: the mock oscillator system is driven as the DemSystem contract says") {
    oscillator_system sys({two_pi, 0.0, 1.0, 0.0}, {two_pi, 0.0, 0.0, 1.0});
    integrate::gear<> gear;
    gear.initialize(sys, 0.0, 1e-3);
    CHECK(sys.force_evaluations == 1);
    gear.step(sys, 0.0, 1e-3);
    CHECK(sys.force_evaluations == 2);  // one evaluation a step
    CHECK(sys.committed_steps == 1);
    CHECK(sys.p.position[0].y() == 0.0);  // no force on y: stays at rest
}

// Measured (g++ 12, Release), T = 2 s, dt = 0.01 .. 0.00125 s (omega0 dt = 0.063 .. 0.008),
// error = max over x, v, angle, angular velocity, relative to the amplitude:
//   exact start, zeta = 0.2:  c0 = 3/16 order 5.02 (6.5e-12 at the smallest dt),
//                             c0 = 3/20 order 5.01 (6.0e-12);
//   exact start, undamped:    c0 = 3/16 order 5.10, c0 = 3/20 order 5.58 (its position error
//                             converges at about 6.5: superconvergence for position-only forces).
// So c0 = 3/20 gains only for position-only forces; with a velocity-dependent force neither set
// converges faster (same order, constants within 10 %), and gear<> keeps c0 = 3/16.
//   zero start (gear::initialize sets r3 = r4 = r5 = 0): order 2.00 for both sets, damped or
//   not. The missing r3 = dt^3 x'''/6 of the first steps leaves a permanent velocity error
//   ~ dt^2 x'''(0): the start-up, not the corrector, limits the default use to second order.
TEST_CASE("gear: measured convergence order on a damped oscillator") {
    const double t_end = 2.0;
    const std::vector<int> steps{200, 400, 800, 1600};
    // Translation: omega0 = 2 pi; rotation: omega0 = 3 pi (the rotation dof is tested too).
    const oscillator free_x{two_pi, 0.0, 1.0, 0.5}, free_r{1.5 * two_pi, 0.0, 0.3, -2.0};
    const oscillator damped_x{two_pi, 0.2 * two_pi, 1.0, 0.5}, damped_r{1.5 * two_pi, 0.2 * 1.5 * two_pi, 0.3, -2.0};
    using velocity_gear = integrate::gear<integrate::gear_velocity_dependent>;
    using position_gear = integrate::gear<integrate::gear_position_only>;

    static_assert(&integrate::gear<>::coefficients() == &integrate::gear_velocity_dependent,
                  "the default corrector is the velocity-dependent set (c0 = 3/16)");
    CHECK(integrate::gear_velocity_dependent.c[0] == 3.0 / 16.0);
    CHECK(integrate::gear_position_only.c[0] == 3.0 / 20.0);

    SUBCASE("exact start: the method's own order") {
        const auto vd_damped = gear_convergence<velocity_gear>(damped_x, damped_r, true, t_end, steps);
        const auto po_damped = gear_convergence<position_gear>(damped_x, damped_r, true, t_end, steps);
        const auto vd_free = gear_convergence<velocity_gear>(free_x, free_r, true, t_end, steps);
        const auto po_free = gear_convergence<position_gear>(free_x, free_r, true, t_end, steps);
        MESSAGE("c0=3/16 damped order " << vd_damped.order() << "\n" << vd_damped.table());
        MESSAGE("c0=3/20 damped order " << po_damped.order() << "\n" << po_damped.table());
        MESSAGE("c0=3/16 undamped order " << vd_free.order() << "\n" << vd_free.table());
        MESSAGE("c0=3/20 undamped order " << po_free.order() << "\n" << po_free.table());
        constexpr double stated = integrate::gear<>::order_value;  // what the integrator states
        CHECK(vd_damped.order() > stated - 0.3);
        CHECK(vd_damped.order() < stated + 0.5);
        CHECK(po_damped.order() > 4.7);
        CHECK(vd_free.order() > 4.7);
        CHECK(po_free.order() > 4.7);
        // The reason for the default: with velocity-dependent forces c0 = 3/20 is not of higher order.
        CHECK(po_damped.order() < vd_damped.order() + 0.3);
        CHECK(vd_damped.error.back() < 1e-10);
        CHECK(po_damped.error.back() < 1e-10);
    }
    SUBCASE("zero start (what initialize does): second order, from the start-up") {
        const auto vd_damped = gear_convergence<velocity_gear>(damped_x, damped_r, false, t_end, steps);
        const auto po_damped = gear_convergence<position_gear>(damped_x, damped_r, false, t_end, steps);
        const auto vd_free = gear_convergence<velocity_gear>(free_x, free_r, false, t_end, steps);
        MESSAGE("zero start: c0=3/16 damped order " << vd_damped.order() << "\n" << vd_damped.table());
        MESSAGE("zero start: c0=3/20 damped order " << po_damped.order());
        MESSAGE("zero start: c0=3/16 undamped order " << vd_free.order());
        CHECK(vd_damped.order() > 1.8);
        CHECK(po_damped.order() > 1.8);
        CHECK(vd_free.order() > 1.8);
        CHECK(vd_damped.error.back() < 1e-5);
    }
}

namespace {
/// x'' = -lambda x' alone: is the integrator stable at lambda dt?
struct pure_damping_system {
    using space_type = space2;
    particle_set<space2> p;
    double lambda;
    drive::none no_driver;
    explicit pure_damping_system(double l) : lambda(l) {
        p.add(Eigen::Vector2d::Zero(), 0.5, 1.0, 1.0, 0, Eigen::Vector2d(1, 0));
    }
    particle_set<space2>& particles() { return p; }
    void evaluate_forces(double) {
        p.force[0] = Eigen::Vector2d(-lambda * p.mass[0] * p.velocity[0].x(), 0.0);
        p.torque[0] = 0.0;
    }
    void end_step(double) {}
    const drive::none& driver() const { return no_driver; }
    periodic_axes periodicity() const { return {}; }
};
template <class Integrator>
bool stable_under_damping(double lambda_dt) {
    pure_damping_system sys(lambda_dt);
    Integrator integrator;
    integrator.initialize(sys, 0.0, 1.0);
    for (int s = 0; s < 2000; ++s) integrator.step(sys, s, 1.0);
    const double v = sys.p.velocity[0].x();
    return std::isfinite(v) && std::abs(v) < 1e-6;
}
}  // namespace

// Measured: the 6-value Gear corrector is stable for a pure velocity damping x'' = -lambda x'
// only up to lambda dt = 0.164 (both coefficient sets; c0 does not enter), against 2.785 for
// RK4 and 2.0 for velocity Verlet. In DEM this bounds dt by the viscous tangential force:
// lambda = gamma_t / m_t with 1/m_t = (1/m_i + 1/m_j)(1 + m r^2 / I) = 3.5 / m_eff for spheres.
// Each integrator states its limit (damping_stability_limit, read by theory::assess_time_step):
// stable 2 % below it, unstable 2 % above.
TEST_CASE_TEMPLATE("integrators: the damping stability limit each states is the measured one", I, integrate::gear<>,
                   integrate::gear<integrate::gear_position_only>, integrate::odeint_rk4,
                   integrate::odeint_velocity_verlet) {
    const double limit = I::damping_stability_limit;
    CHECK(stable_under_damping<I>(0.98 * limit));
    CHECK_FALSE(stable_under_damping<I>(1.02 * limit));
}

// ---------------------------------------------------------------------------------------------
// Gear vs odeint steppers on the same small DEM system.
namespace {
using hertz_model = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
template <class Integrator>
using wall_box_sim = simulation<space2, hertz_model, Integrator, boundary::box_walls, drive::none>;

struct dem_state {
    std::vector<Eigen::Vector2d> x, v;
    std::vector<double> w;
    std::size_t max_touching_pairs = 0;
};

/// Four Hertz discs with friction in a 4 cm box under gravity: pair and wall contacts, sliding
/// and sticking, within 30 ms. `dissipative` false: elastic and frictionless.
template <class Integrator>
dem_state run_four_discs(double dt, bool dissipative) {
    const double t_end = 0.03;
    hertz_model::pair_parameters pp;
    pp.normal.damping_time = dissipative ? 1.5e-6 : 0.0;
    pp.tangential.damping = dissipative ? 1.0 : 0.0;
    pp.tangential.friction = dissipative ? 0.3 : 0.0;
    pair_table<hertz_model::pair_parameters> table(1, pp);
    wall_box_sim<Integrator> sim({material{"glass", 5e6, 0.45, 2500}}, table, boundary::box_walls(0.0, 0.04, 0.0));
    const body_model sphere;
    auto& p = sim.particles();
    p.add(Eigen::Vector2d(0.006, 0.0052), 0.005, 2500, 0, sphere, Eigen::Vector2d(0.6, 0.0));
    p.add(Eigen::Vector2d(0.02, 0.008), 0.006, 2500, 0, sphere, Eigen::Vector2d(-0.3, -0.2));
    p.add(Eigen::Vector2d(0.03, 0.02), 0.0045, 2500, 0, sphere, Eigen::Vector2d(0.4, -0.5));
    p.add(Eigen::Vector2d(0.016, 0.022), 0.005, 2500, 0, sphere, Eigen::Vector2d(-0.2, -0.8));
    p.angular_velocity[0] = 30.0;
    sim.initialize(dt);
    dem_state out;
    const long n = std::lround(t_end / dt);
    for (long s = 0; s < n; ++s) {
        sim.step();
        out.max_touching_pairs = std::max(out.max_touching_pairs, sim.touching_pairs());
    }
    out.x = p.position;
    out.v = p.velocity;
    out.w = p.angular_velocity;
    return out;
}

/// Max over particles of |dx| / 1 cm, |dv| / (1 m/s), |dw| r / (1 m/s).
double state_difference(const dem_state& a, const dem_state& b) {
    double e = 0.0;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
        e = std::max(e, (a.x[i] - b.x[i]).norm() / 0.01);
        e = std::max(e, (a.v[i] - b.v[i]).norm());
        e = std::max(e, std::abs(a.w[i] - b.w[i]) * 0.005);
    }
    return e;
}

template <class Integrator>
convergence dem_convergence(const dem_state& reference, bool dissipative) {
    convergence out;
    for (double dt : {1e-5, 5e-6, 2.5e-6, 1.25e-6, 6.25e-7}) {
        out.dt.push_back(dt);
        out.error.push_back(state_difference(run_four_discs<Integrator>(dt, dissipative), reference));
    }
    return out;
}
}  // namespace

// Measured against RK4 at dt = 1.5625e-7 (errors at dt = 1e-5 .. 6.25e-7):
//   dissipative: gear 5.6e-6 .. 3.7e-8 (fitted order 1.8), rk4 3.5e-6 .. 1.8e-8 (1.9),
//                velocity Verlet 2.0e-3 .. 1.2e-4 (1.00: first order, forces use the old velocity);
//   elastic, frictionless: gear 2.7e-5 .. 9.6e-9 (2.9), rk4 5.3e-6 .. 9.4e-9 (2.3), vV order 2.2.
// Contacts make the right-hand side non-smooth (Hertz d^{3/2}, the d^{1/2} damping at contact
// onset, the Coulomb switch), so the high-order methods drop to about second order here.
TEST_CASE("gear, odeint_rk4 and odeint_velocity_verlet agree on a DEM system as dt shrinks") {
    for (bool dissipative : {true, false}) {
        CAPTURE(dissipative);
        const auto reference = run_four_discs<integrate::odeint_rk4>(1.5625e-7, dissipative);
        CHECK(reference.max_touching_pairs >= 1);
        const auto gear = dem_convergence<integrate::gear<>>(reference, dissipative);
        const auto rk4 = dem_convergence<integrate::odeint_rk4>(reference, dissipative);
        const auto verlet = dem_convergence<integrate::odeint_velocity_verlet>(reference, dissipative);
        MESSAGE("gear order " << gear.order() << "\n" << gear.table());
        MESSAGE("rk4 order " << rk4.order() << "\n" << rk4.table());
        MESSAGE("velocity verlet order " << verlet.order() << "\n" << verlet.table());
        CHECK(gear.order() > 1.5);
        CHECK(rk4.order() > 1.5);
        CHECK(gear.error.back() < 1e-7);
        CHECK(rk4.error.back() < 1e-7);
        if (dissipative) {
            CHECK(verlet.order() == doctest::Approx(1.0).epsilon(0.05));
            CHECK(verlet.error.back() < 3e-4);
        } else {
            CHECK(verlet.order() > 1.8);
            CHECK(verlet.error.back() < 1e-6);
        }
        // Gear and RK4 agree with each other far better than either agrees with Verlet.
        CHECK(state_difference(run_four_discs<integrate::gear<>>(6.25e-7, dissipative),
                               run_four_discs<integrate::odeint_rk4>(6.25e-7, dissipative)) < 1e-7);
    }
}

// ---------------------------------------------------------------------------------------------
// prescribed_velocity: v_x = A sin(2 pi f t) exactly; y and rotation integrated.
namespace {
template <class Integrator>
using driven_sim = simulation<space2, hertz_model, Integrator, boundary::box_walls, drive::oscillating>;
}

TEST_CASE_TEMPLATE("prescribed_velocity drives v_x exactly, leaves y and rotation free", Integrator, integrate::gear<>,
                   integrate::odeint_rk4, integrate::odeint_velocity_verlet) {
    const double amplitude = 0.2, frequency = 20.0, radius = 0.005, dt = 2e-6;
    const double x0 = 0.05, y0 = radius + 2e-3, w0 = 5.0, g = 9.81;
    hertz_model::pair_parameters pp;
    pp.tangential.damping = 1.0;
    pair_table<hertz_model::pair_parameters> table(1, pp);
    driven_sim<Integrator> sim({material{"glass", 5e6, 0.45, 2500}}, table, boundary::box_walls(0.0, 0.1, 0.0),
                               drive::oscillating(0, 0, drive::sinusoid{amplitude, frequency, 0.0}));
    const std::size_t i = sim.particles().add(Eigen::Vector2d(x0, y0), radius, 2500, 0, body_model{});
    sim.particles().angular_velocity[i] = w0;
    sim.initialize(dt);
    const auto& p = sim.particles();
    const double w = two_pi * frequency;
    const double fall_time = std::sqrt(2.0 * 2e-3 / g);  // until it touches the floor
    double max_vx_error = 0.0, max_x_error = 0.0, max_fall_error = 0.0, max_spin_error = 0.0;
    double min_y = y0, max_spin_change = 0.0;
    while (sim.time() < 0.1) {
        sim.step();
        const double t = sim.time();
        max_vx_error = std::max(max_vx_error, std::abs(p.velocity[i].x() - amplitude * std::sin(w * t)));
        max_x_error =
            std::max(max_x_error, std::abs(p.position[i].x() - (x0 + amplitude / w * (1.0 - std::cos(w * t)))));
        if (t < 0.95 * fall_time) {  // free flight: y falls freely, rotation keeps its rate
            max_fall_error = std::max(max_fall_error, std::abs(p.position[i].y() - (y0 - 0.5 * g * t * t)));
            max_spin_error = std::max(max_spin_error, std::abs(p.angular_velocity[i] - w0));
        }
        min_y = std::min(min_y, p.position[i].y());
        max_spin_change = std::max(max_spin_change, std::abs(p.angular_velocity[i] - w0));
    }
    CHECK(max_vx_error < 1e-12);
    CHECK(max_x_error < 1e-12);
    CHECK(max_fall_error < 1e-12);
    CHECK(max_spin_error < 1e-12);
    // After landing: the floor holds the disc (y integrated, it neither sinks nor is pinned)
    // and floor friction turns it (rotation integrated), while v_x still follows the drive.
    // Elastic Hertz bound on the landing overlap: 1/2 m v^2 + m g d = 2/5 k d^{5/2}.
    const material glass{"glass", 5e6, 0.45, 2500};
    const double k = 4.0 / 3.0 * effective_modulus(glass, glass) * std::sqrt(radius);
    const double impact_speed = std::sqrt(2.0 * g * 2e-3);
    double max_overlap = 0.0;
    for (int iteration = 0; iteration < 50; ++iteration)
        max_overlap = std::pow((0.5 * impact_speed * impact_speed + g * max_overlap) * p.mass[i] / (0.4 * k), 0.4);
    CHECK(min_y < radius - 0.5 * max_overlap);
    CHECK(min_y > radius - 1.001 * max_overlap);
    CHECK(p.position[i].y() < radius + 1e-3);
    CHECK(max_spin_change > 10.0);
    CHECK(std::abs(p.angular_velocity[i]) < amplitude / radius + w0);
}

// ---------------------------------------------------------------------------------------------
// The paper's viscous tangential force (gamma_t = 10 N s/m) on its smallest discs (d = 0.8 cm,
// sphere mass 6.7e-4 kg) in a hexagonal packing under gravity. In the mode where neighbours
// spin the same way every contact slips at 2 a w, so lambda = 2 z gamma_t a^2 / I = 5 z gamma_t / m:
// 3.0e5 1/s for the z = 4 loaded contacts, and Gear is stable only for
// dt < 0.164 / lambda = 5.5e-7 s. Above it the spin chatters until the Coulomb cap bounds it.
// Measured at t = 0.05 s (mean rotational kinetic energy per disc, second half of the run):
//   gear dt = 5e-7 s: 2.2e-16 J, the same as RK4 at dt = 1e-6 s (2.2e-16 J: converged);
//   gear dt = 1e-6 s (the paper's step): 4.2e-13 J, about 1900 times more (spins up to
//   ~0.04 rad/s instead of ~1e-3): the paper's rest criterion, 1e-15 J per particle, is out of reach.
namespace {
template <class Integrator>
double packed_rotational_energy(double dt) {
    hertz_model::pair_parameters pp;  // the paper's: a = 1.5e-6 s, gamma_t = 10 N s/m, mu = 0.3
    pp.tangential = {10.0, 0.3};
    const double d = 0.008, width = 10 * d;
    simulation<space2, hertz_model, Integrator, boundary::periodic_x, drive::none> sim(
        {material{"glass", 5e6, 0.45, 2500}}, pair_table<hertz_model::pair_parameters>(1, pp),
        boundary::periodic_x(0.0, width, 0.0));
    std::mt19937_64 rng(3);
    for (int layer = 0; layer < 4; ++layer)
        for (int c = 0; c < 10; ++c) {
            const Eigen::Vector2d x((c + 0.5 * (layer % 2) + 0.25) * d, 0.5 * d + layer * d * std::sqrt(3.0) / 2.0);
            const auto i = sim.particles().add(x, 0.5 * d, 2500, 0, body_model{});
            sim.particles().angular_velocity[i] = 1e-3 * (static_cast<double>(rng() % 2001) / 1000.0 - 1.0);
        }
    sim.initialize(dt);
    const auto steps = static_cast<std::uint64_t>(std::llround(0.05 / dt));
    double energy = 0.0;
    int samples = 0;
    const auto& p = sim.particles();
    for (std::uint64_t s = 1; s <= steps; ++s) {
        sim.step();
        if (2 * s < steps || s % 100 != 0) continue;
        for (std::size_t i = 0; i < p.size(); ++i)
            energy += 0.5 * p.angular_velocity[i] * p.angular_velocity[i] / p.inverse_inertia[i];
        ++samples;
    }
    return energy / (samples * static_cast<double>(p.size()));
}
}  // namespace

TEST_CASE("gear: the paper's tangential damping makes dt = 1e-6 s unstable in a packing") {
    const double gear_paper = packed_rotational_energy<integrate::gear<>>(1e-6);
    const double gear_fine = packed_rotational_energy<integrate::gear<>>(5e-7);
    const double rk4 = packed_rotational_energy<integrate::odeint_rk4>(1e-6);
    MESSAGE("rotational KE per disc: gear dt=1e-6 " << gear_paper << " J, gear dt=5e-7 " << gear_fine
                                                    << " J, rk4 dt=1e-6 " << rk4 << " J");
    CHECK(gear_fine == doctest::Approx(rk4).epsilon(0.1));
    CHECK(gear_paper > 100.0 * gear_fine);
}
