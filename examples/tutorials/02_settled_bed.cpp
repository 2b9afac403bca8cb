// Tutorial 2: a bed of discs poured into a box and left to settle under gravity, with a checked
// time step, a ParaView file of the result and a check that it came to rest.
//
// The paper's contact law again, now with the walls of a box (floor and two sides) and the
// integrator the production runs use: position Verlet with the tangential force solved
// implicitly (verlet_implicit_friction), which is stable at steps Gear is not. The time step is
// checked first (theory::assess_time_step: 50 steps per shortest contact). The bed is written to
// bed.vtp (ParaView). Exit status 1 unless the bed ends at rest and inside the box.
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/io/vtk.hpp>
#include <talus/theory/time_step.hpp>

#include <cstdio>
#include <random>

namespace tl = talus;

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
using bed = tl::simulation<tl::space2, paper_contact, tl::integrate::verlet_implicit_friction, tl::boundary::box_walls,
                           tl::drive::none>;

int main() {
    const tl::material glass{"glass", 5e6, 0.45, 2500.0};
    const double d = 0.01, width = 20 * d;  // mean diameter, box width [m]
    bed sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
            tl::boundary::box_walls(0.0, width, 0.0));  // walls at x = 0 and width, floor at y = 0
    sim.gravity() = Eigen::Vector2d(0.0, -9.81);

    // 300 discs, diameters uniform in [0.8, 1.2] d, on a loose lattice above the floor.
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> size(0.8, 1.2), jitter(-0.1, 0.1);
    const tl::body_model sphere;
    for (int k = 0; k < 300; ++k) {
        const double x = (k % 15 + 0.75 + jitter(rng)) * 1.3 * d, y = (k / 15 + 0.75) * 1.3 * d;
        sim.particles().add({x, y}, 0.5 * d * size(rng), glass.density, 0, sphere);
    }

    const double dt = 1e-5;
    const auto report = tl::theory::assess_time_step(sim, dt, 1.0);  // impacts up to 1 m/s
    if (report.too_large()) {
        std::printf("dt refused: %s\n", report.refusal().c_str());
        return 1;
    }
    std::printf("dt = %g s: %.0f steps per shortest contact (t_c = %.3g s)\n", dt, report.contact_time / dt,
                report.contact_time);

    sim.initialize(dt);
    for (int tenth = 1; tenth <= 10; ++tenth) {  // 1 s of simulated time
        sim.run(10000);
        std::printf("t = %.1f s  kinetic energy per disc %.3g J\n", sim.time(), sim.kinetic_energy() / 300.0);
    }
    tl::io::write_vtp("bed.vtp", sim.particles(), sim.time());

    double top = 0.0;
    bool inside = true;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) {
        const auto& x = sim.particles().position[i];
        top = std::max(top, x.y() / d);
        inside = inside && x.x() > 0.0 && x.x() < width && x.y() > 0.0;
    }
    // The paper's tangential force is viscous up to the Coulomb cap: it holds nothing at zero
    // slip, so the bed creeps on at a trickle of energy instead of coming to a static rest.
    const double energy = sim.kinetic_energy() / 300.0;
    std::printf("bed height %.1f d, written to bed.vtp\n", top);
    const bool settled = inside && energy < 1e-9;
    std::printf("%s\n", settled ? "settled" : "NOT settled");
    return settled ? 0 : 1;
}
