// Tutorial 5: a run saved to a checkpoint and continued from it by a fresh program state, bit for
// bit the run that never stopped.
//
// A checkpoint holds the complete state: particles, time, contact history, the integrator's own
// state (Gear's scaled derivatives) and the driver's. Loading checks that the receiving simulation
// has the same configuration (types, materials, contact parameters, walls, gravity). Extra named
// records carry what the program needs besides (here a step count). An integrator without
// checkpoint support (odeint_velocity_verlet) does not compile with save_checkpoint.
// Exit status 1 unless the continued run ends in the same bits.
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/io/checkpoint.hpp>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

namespace tl = talus;

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
using shaken_box =
    tl::simulation<tl::space2, paper_contact, tl::integrate::gear<>, tl::boundary::box_walls, tl::drive::oscillating>;

/// Everything but the particles: what a program that resumes builds again.
shaken_box make_box() {
    const tl::material glass{"glass", 5e6, 0.45, 2500.0};
    shaken_box sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
                   tl::boundary::box_walls(0.0, 0.1, 0.0),
                   tl::drive::oscillating(0, 0, tl::drive::sinusoid{0.2, 20.0, 0.0}));  // particle 0 shakes along x
    sim.gravity() = Eigen::Vector2d(0.0, -9.81);
    return sim;
}

bool same_bits(const shaken_box& a, const shaken_box& b) {
    const auto& p = a.particles();
    const auto& q = b.particles();
    return p.size() == q.size() && a.time() == b.time() &&
           std::memcmp(p.position.data(), q.position.data(), p.size() * sizeof(p.position[0])) == 0 &&
           std::memcmp(p.velocity.data(), q.velocity.data(), p.size() * sizeof(p.velocity[0])) == 0 &&
           std::memcmp(p.angular_velocity.data(), q.angular_velocity.data(), p.size() * sizeof(double)) == 0;
}

int main() {
    shaken_box run = make_box();
    std::mt19937_64 rng(2);
    std::uniform_real_distribution<double> size(0.4, 0.6);
    run.particles().add({0.05, 0.012}, 0.012, 1000.0, 0, tl::body_model{});  // the shaken disc
    for (int k = 0; k < 80; ++k)
        run.particles().add({(k % 8 + 0.6) * 0.012, 0.03 + (k / 8) * 0.012}, 0.01 * size(rng), 2500.0, 0,
                            tl::body_model{});
    run.initialize(5e-7);
    run.run(20000);

    tl::io::checkpoint_extra extra;
    extra.put("tutorial.steps_done", static_cast<std::uint64_t>(run.step_count()));
    tl::io::save_checkpoint(run, "shaken.checkpoint", extra);  // atomic: a temporary file, then a rename
    run.run(20000);                                            // the run that never stopped

    shaken_box resumed = make_box();  // no particles: the checkpoint brings them
    const auto back = tl::io::load_checkpoint(resumed, "shaken.checkpoint");
    std::printf("resumed at step %llu (t = %g s)\n",
                static_cast<unsigned long long>(back.get<std::uint64_t>("tutorial.steps_done")), resumed.time());
    resumed.run(20000);

    const bool same = same_bits(run, resumed);
    std::printf("after %llu steps: %s\n", static_cast<unsigned long long>(resumed.step_count()),
                same ? "the same bits as the uninterrupted run" : "DIFFERENT from the uninterrupted run");
    return same ? 0 : 1;
}
