// Tutorial 6: an integrator of your own, in one struct. Symplectic Euler (velocity, then
// position) states its facts where talus looks for them, needs no registration anywhere else,
// and steps the bounce of tutorial 4 against Gear at a fine step.
//
// What a type must do to be an integrate::integrator (integrate/concepts.hpp): initialize and
// step a DemSystem, impose the driver's prescribed values (drive::impose), evaluate forces once
// per step and end the step. The optional facts: `order_value`, `damping_stability_limit` (read
// by theory::assess_time_step), `save_checkpoint`/`load_checkpoint` (io::save_checkpoint compiles
// only with them). Exit status 1 if the bounce differs from the reference by more than 1e-3 m/s.
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/core/dof.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/drive/impose.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/theory/time_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string_view>

namespace tl = talus;

/// v += dt a(x, v); x += dt v, every degree of freedom (translation and rotation alike).
struct symplectic_euler {
    static constexpr std::string_view name() { return "symplectic-euler"; }
    static constexpr int order_value = 1;
    static constexpr double damping_stability_limit = 2.0;  // v (1 - lambda dt) decays for lambda dt < 2

    template <class System>
    void initialize(System& s, double t, double) {
        tl::drive::impose(s.driver(), s.particles(), t);
        s.evaluate_forces(t);
    }
    template <class System>
    void step(System& s, double t, double dt) {
        auto& p = s.particles();
        for (std::size_t i = 0; i < p.size(); ++i)
            for (int d = 0; d < System::space_type::dof; ++d) {
                tl::rate(p, i, d) += dt * tl::acceleration(p, i, d);
                tl::coordinate(p, i, d) += dt * tl::rate(p, i, d);
            }
        if (const auto axes = s.periodicity(); axes.any())
            for (auto& x : p.position) axes.wrap(x);
        tl::drive::impose(s.driver(), p, t + dt);
        s.evaluate_forces(t + dt);
        s.end_step(t + dt);
    }
    // Its state between steps is the particles' own: a checkpoint needs nothing more.
    template <class Writer>
    void save_checkpoint(Writer&) const {}
    template <class Reader>
    void load_checkpoint(const Reader&, std::size_t) {}
};
static_assert(tl::integrate::integrator<symplectic_euler>);
static_assert(tl::io::checkpointable_integrator<symplectic_euler>);

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
const tl::material glass{"glass", 5e6, 0.45, 2500.0};
constexpr double radius = 0.005;

struct outcome {
    double vx, vy, spin, limit_dt;
};

template <class Integrator>
outcome bounce(double dt) {
    using one_disc = tl::simulation<tl::space2, paper_contact, Integrator, tl::boundary::box_walls, tl::drive::none>;
    one_disc sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
                 tl::boundary::box_walls(-1.0, 1.0, 0.0));
    sim.gravity().setZero();
    auto& p = sim.particles();
    p.add({0.0, radius + 1e-4}, radius, glass.density, 0, tl::body_model{}, {0.7, -0.7});
    p.angular_velocity[0] = -300.0;
    const double limit_dt = tl::theory::assess_time_step(sim, dt, 1.0).damping_limit_dt;
    sim.initialize(dt);
    while (p.position[0].y() < radius + 2e-4) sim.step();
    return {p.velocity[0].x(), p.velocity[0].y(), p.angular_velocity[0], limit_dt};
}

int main() {
    const outcome reference = bounce<tl::integrate::gear<>>(1e-8);
    const outcome own = bounce<symplectic_euler>(1e-7);
    const double error = std::max({std::abs(own.vx - reference.vx), std::abs(own.vy - reference.vy),
                                   std::abs(own.spin - reference.spin) * radius});
    std::printf("gear6 at 1e-8 s:            v = (%+.5f, %+.5f) m/s, w = %+.2f rad/s\n", reference.vx, reference.vy,
                reference.spin);
    std::printf(
        "symplectic-euler at 1e-7 s: v = (%+.5f, %+.5f) m/s, w = %+.2f rad/s (error %.1e; order %d; the time-step "
        "check's damping limit for it: %.2g s)\n",
        own.vx, own.vy, own.spin, error, symplectic_euler::order_value, own.limit_dt);
    return error < 1e-3 ? 0 : 1;
}
