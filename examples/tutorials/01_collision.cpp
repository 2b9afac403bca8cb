// Tutorial 1: a simulation type, two discs, one head-on collision, and the theory it must match.
//
// The paper's model in three policies: the contact law (viscoelastic Hertz normal force, viscous
// tangential force capped by Coulomb friction), the integrator (6-value Gear) and the boundary
// (none here). The coefficient of restitution and the contact time of the run are compared with
// theory::viscoelastic_collision, an accurate integration of the same law independent of the
// engine. Exit status 1 if they differ by more than 1e-4 (relative).
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/theory/hertz.hpp>

#include <cmath>
#include <cstdio>

namespace tl = talus;

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
using two_discs = tl::simulation<tl::space2, paper_contact, tl::integrate::gear<>, tl::boundary::open, tl::drive::none>;

int main() {
    const tl::material glass{"glass", 5e6, 0.45, 2500.0};  // E [Pa], nu, density [kg/m^3]
    paper_contact::pair_parameters law;
    law.normal.damping_time = 1.5e-6;  // the paper's a [s]
    law.tangential = {10.0, 0.5};      // gamma_t [N s/m], mu: no tangential slip head-on
    two_discs sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, law));
    sim.gravity().setZero();

    // Two equal discs (sphere masses, the paper's choice) approaching at 1 m/s.
    const double r = 0.005, speed = 1.0;
    const tl::body_model sphere;
    sim.particles().add({0.0, 0.0}, r, glass.density, 0, sphere, {0.5 * speed, 0.0});
    sim.particles().add({2.0 * r + 1e-5, 0.0}, r, glass.density, 0, sphere, {-0.5 * speed, 0.0});

    const double dt = 1e-8;
    sim.initialize(dt);
    // The contact lasts while the normal force pushes the discs apart (the viscoelastic force
    // returns to zero slightly before the discs part geometrically).
    const auto& p = sim.particles();
    const auto pushed = [&] { return p.force[0].x() < 0.0; };
    long contact_steps = 0;
    while (!pushed()) sim.step();  // approach
    while (pushed()) sim.step(), ++contact_steps;
    while (sim.touching_pairs() > 0) sim.step();
    const double restitution = (p.velocity[1].x() - p.velocity[0].x()) / speed;
    const double contact_time = static_cast<double>(contact_steps) * dt;  // to within one step

    const double m = sphere.mass(r, glass.density);
    const auto theory = tl::theory::viscoelastic_collision(law.normal.damping_time,
                                                           tl::theory::pair_contact(glass, r, m, glass, r, m), speed);
    std::printf("restitution   %.6f  (theory %.6f)\n", restitution, theory.restitution);
    std::printf("contact time  %.4g s (theory %.4g s, %ld steps of %.0e s)\n", contact_time, theory.contact_time,
                contact_steps, dt);
    const bool agree = std::abs(restitution - theory.restitution) < 1e-4 * theory.restitution &&
                       std::abs(contact_time - theory.contact_time) < 2.0 * dt + 1e-4 * theory.contact_time;
    std::printf("%s\n", agree ? "agrees with theory" : "DIFFERS from theory");
    return agree ? 0 : 1;
}
