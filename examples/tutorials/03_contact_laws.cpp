// Tutorial 3: the contact law is a template argument. One disc bounces off the floor with three
// normal laws, each checked against its own theory; the rest of the program does not change.
//
// contact::model<Normal, Tangential> composes any normal law with any tangential law (the
// tangential one, contact::viscous_coulomb here, does nothing head-on). A law of your own is
// one header modelling contact::normal_law (contact/concepts.hpp). Exit status 1 if a measured
// restitution differs from its theory by more than 1e-4 (relative).
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_dashpot.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/linear_spring_dashpot.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/theory/hertz.hpp>

#include <cmath>
#include <cstdio>

namespace tl = talus;

const tl::material glass{"glass", 5e6, 0.45, 2500.0};
constexpr double radius = 0.005, speed = 1.0;

/// The measured coefficient of restitution of a disc dropped at `speed` onto the floor.
template <class Normal>
double bounce(const typename Normal::parameters& law) {
    using contact = tl::contact::model<Normal, tl::contact::viscous_coulomb>;
    using one_disc =
        tl::simulation<tl::space2, contact, tl::integrate::gear<>, tl::boundary::box_walls, tl::drive::none>;
    typename contact::pair_parameters pair;
    pair.normal = law;
    one_disc sim({glass}, tl::pair_table<typename contact::pair_parameters>(1, pair),
                 tl::boundary::box_walls(-1.0, 1.0, 0.0));
    sim.gravity().setZero();
    sim.particles().add({0.0, radius + 1e-5}, radius, glass.density, 0, tl::body_model{}, {0.0, -speed});
    sim.initialize(1e-8);
    const auto& p = sim.particles();
    while (p.force[0].y() <= 0.0) sim.step();  // until the floor pushes
    while (p.force[0].y() > 0.0) sim.step();   // until it stops pushing
    return p.velocity[0].y() / speed;
}

bool report(const char* law, double measured, double theory) {
    const bool agree = std::abs(measured - theory) < 1e-4 * theory;
    std::printf("%-22s e = %.6f  (theory %.6f)  %s\n", law, measured, theory, agree ? "agrees" : "DIFFERS");
    return agree;
}

int main() {
    const double m = tl::body_model{}.mass(radius, glass.density);
    const auto floor = tl::theory::wall_contact(glass, radius, m, glass);
    bool ok = true;

    // Viscoelastic Hertz (the paper's): F = k sqrt(x) (x + a x').
    const tl::contact::hertz_viscoelastic::parameters viscoelastic{1.5e-5};
    ok &= report("hertz_viscoelastic", bounce<tl::contact::hertz_viscoelastic>(viscoelastic),
                 tl::theory::viscoelastic_collision(viscoelastic.damping_time, floor, speed).restitution);

    // Hertz with a constant dashpot (LAMMPS's closest law): F = k x^{3/2} + eta x'.
    const tl::contact::hertz_dashpot::parameters dashpot{0.05};
    ok &= report("hertz_dashpot", bounce<tl::contact::hertz_dashpot>(dashpot),
                 tl::theory::hertz_dashpot_collision(floor, dashpot.damping, speed).restitution);

    // Linear spring-dashpot, set by its restitution: F = k x + gamma x'.
    const tl::contact::linear_spring_dashpot::parameters linear{1e4, 0.7};
    ok &= report("linear_spring_dashpot", bounce<tl::contact::linear_spring_dashpot>(linear),
                 tl::theory::linear_dashpot_collision(m, linear, speed).restitution);
    return ok ? 0 : 1;
}
