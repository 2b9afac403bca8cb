// Tutorial 4: the integrator is a template argument. A spinning disc hits the floor obliquely
// (its topspin makes it slide, friction speeds it up) under Gear, Boost.Odeint's RK4 and the implicit-friction Verlet,
// each at its own step, against Gear at a step 100 times finer.
//
// Each integrator states its facts (integrate/concepts.hpp): its order, the largest lambda dt it
// is stable at under a viscous force (the time-step check reads it), and its checkpoint state.
// Any Boost.Odeint stepper runs through integrate::odeint_first_order<Stepper>. Exit status 1 if
// an outgoing velocity or spin differs from the reference by more than 1e-3 m/s (spin times radius).
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/integrate/odeint.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/theory/time_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace tl = talus;

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
const tl::material glass{"glass", 5e6, 0.45, 2500.0};
constexpr double radius = 0.005;

struct outcome {
    double vx, vy, spin;  // after the bounce [m/s], [rad/s]
    double limit_dt;      // the time-step check's damping limit for this integrator [s]
};

template <class Integrator>
outcome bounce(double dt) {
    using one_disc = tl::simulation<tl::space2, paper_contact, Integrator, tl::boundary::box_walls, tl::drive::none>;
    one_disc sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
                 tl::boundary::box_walls(-1.0, 1.0, 0.0));
    sim.gravity().setZero();
    auto& p = sim.particles();
    p.add({0.0, radius + 1e-4}, radius, glass.density, 0, tl::body_model{}, {0.7, -0.7});
    p.angular_velocity[0] = -300.0;  // topspin: the contact point slides backwards, friction drives it on
    const auto check = tl::theory::assess_time_step(sim, dt, 1.0);
    sim.initialize(dt);
    while (p.position[0].y() < radius + 2e-4) sim.step();  // in, bounce, out
    return {p.velocity[0].x(), p.velocity[0].y(), p.angular_velocity[0], check.damping_limit_dt};
}

template <class Integrator>
bool compare(double dt, const outcome& reference) {
    const outcome o = bounce<Integrator>(dt);
    const double error = std::max(
        {std::abs(o.vx - reference.vx), std::abs(o.vy - reference.vy), std::abs(o.spin - reference.spin) * radius});
    const double limit = Integrator::damping_stability_limit;
    const std::string stability = limit > 1e100
                                      ? "stable at any lambda dt"
                                      : "stable to lambda dt = " + std::to_string(limit).substr(0, 5) +
                                            " (dt <= " + std::to_string(o.limit_dt * 1e6).substr(0, 4) + " us here)";
    std::printf("%-24s order %d, %-38s dt = %.0e s: v = (%+.5f, %+.5f) m/s, w = %+.2f rad/s, error %.1e%s\n",
                std::string(Integrator::name()).c_str(), static_cast<int>(Integrator::order_value), stability.c_str(),
                dt, o.vx, o.vy, o.spin, error, error < 1e-3 ? "" : " (TOO LARGE)");
    return error < 1e-3;
}

int main() {
    const outcome reference = bounce<tl::integrate::gear<>>(1e-8);
    std::printf("reference (gear6, dt = 1e-8 s): v = (%+.5f, %+.5f) m/s, w = %+.2f rad/s\n", reference.vx, reference.vy,
                reference.spin);
    bool ok = compare<tl::integrate::gear<>>(1e-6, reference);
    ok &= compare<tl::integrate::odeint_rk4>(1e-6, reference);
    ok &= compare<tl::integrate::verlet_implicit_friction>(1e-5, reference);
    return ok ? 0 : 1;
}
