// Tutorial 8: a contact law of your own, in one struct. A purely elastic Hooke spring,
// F_n = k x, modelled as contact::normal_law (contact/concepts.hpp) and composed with the
// library's tangential law; beside it the time-step advice the programs' check asks every law for
// (theory::assess_time_step finds it by argument-dependent lookup). Nothing else in talus
// registers the law.
//
// Checked against its theory: a disc bouncing off the floor at v leaves at v (e = 1), its contact
// lasts pi sqrt(m / k) and its deepest overlap is v sqrt(m / k); the time-step check recommends
// a fiftieth of the shortest contact, that of two such discs (m_eff = m / 2). Exit status 1 if any differs by more than
// 1e-4 (relative).
#include <talus/boundary/box.hpp>
#include <talus/contact/concepts.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/theory/hertz.hpp>
#include <talus/theory/time_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace my_laws {

/// F_n = k x: the law's parameters (per material pair), what it keeps per contact, its force and
/// the energy it stores.
struct hooke {
    struct parameters {
        double stiffness = 1e4;  ///< k [N/m]
    };
    struct pair_cache {
        double stiffness;
    };
    static pair_cache make_cache(const talus::contact::pair_info&, const parameters& p) { return {p.stiffness}; }
    static double force(const pair_cache& c, double overlap, double /*overlap_rate*/) { return c.stiffness * overlap; }
    static double elastic_energy(const pair_cache& c, double overlap) { return 0.5 * c.stiffness * overlap * overlap; }
};
static_assert(talus::contact::normal_law<hooke>);

/// A half period of the spring, pi sqrt(m_eff / k), whatever the speed.
inline double contact_time(double effective_mass, const hooke::parameters& p) {
    return std::numbers::pi * std::sqrt(effective_mass / p.stiffness);
}

/// What theory::assess_time_step asks of a normal law: the contact time of a head-on contact and
/// the step that resolves it with `steps_per_contact` steps.
inline talus::theory::time_step_advice advise_time_step(const talus::theory::head_on_contact& c,
                                                        const hooke::parameters& p, double /*max_impact_speed*/,
                                                        double steps_per_contact) {
    const double tc = contact_time(c.effective_mass, p);
    return {tc, steps_per_contact, tc / steps_per_contact};
}

}  // namespace my_laws

namespace tl = talus;
using contact = tl::contact::model<my_laws::hooke, tl::contact::viscous_coulomb>;
using one_disc = tl::simulation<tl::space2, contact, tl::integrate::gear<>, tl::boundary::box_walls, tl::drive::none>;

bool report(const char* what, double measured, double theory) {
    const bool agree = std::abs(measured - theory) <= 1e-4 * std::abs(theory);
    std::printf("%-28s %.6g  (theory %.6g)  %s\n", what, measured, theory, agree ? "agrees" : "DIFFERS");
    return agree;
}

int main() {
    const tl::material glass{"glass", 5e6, 0.45, 2500.0};
    constexpr double radius = 0.005, speed = 0.5, dt = 1e-8;
    contact::pair_parameters pair;
    pair.normal.stiffness = 2e4;
    one_disc sim({glass}, tl::pair_table<contact::pair_parameters>(1, pair), tl::boundary::box_walls(-1.0, 1.0, 0.0));
    sim.gravity().setZero();
    sim.particles().add({0.0, radius + 1e-6}, radius, glass.density, 0, tl::body_model{}, {0.0, -speed});
    sim.initialize(dt);

    // The floor has infinite mass, so the effective mass is the disc's.
    const double m = sim.particles().mass[0];
    const auto& p = sim.particles();
    while (p.force[0].y() <= 0.0) sim.step();  // until the floor pushes
    const double touch = sim.time();
    double deepest = 0.0;
    while (p.force[0].y() > 0.0) {
        sim.step();
        deepest = std::max(deepest, radius - p.position[0].y());
    }
    const double tc = my_laws::contact_time(m, pair.normal);

    bool ok = report("restitution e", p.velocity[0].y() / speed, 1.0);
    ok &= report("contact time [s]", sim.time() - touch, tc);
    ok &= report("deepest overlap [m]", deepest, speed * std::sqrt(m / pair.normal.stiffness));
    // The programs' time-step check, with the law's own advice: a lone disc meets only the floor.
    const auto check = tl::theory::assess_time_step(sim, dt, speed);
    const double shortest = my_laws::contact_time(m, pair.normal);
    ok &= report("recommended dt [s]", check.recommended_dt, shortest / tl::theory::default_steps_per_contact);
    return ok ? 0 : 1;
}
