// Tutorial 7: an observer of one's own, called by the runner (talus::run::run_to) every N steps of
// a pile settling in a box; it records the kinetic and the potential energy.
//
// An observer (talus/run/concepts.hpp) says when it wants to be called (`when()`, a
// run::schedule: every N steps, at given steps, at the last step) and is called with the
// simulation at those steps. Optional hooks: start, finish, save/load of its own state for
// checkpoints, failed. The runner ends its chunks of steps at every observer's step, so what an
// observer sees does not depend on what else observes the run, and the bits of the run are those
// of plain sim.run(n). The general observers (ParaView series, LAMMPS dump) are in
// talus/run/observers.hpp.
//
// Checks: before the discs land they fall freely, so the kinetic energy is (1/2) M g^2 t^2 and
// kinetic plus potential energy stays what it was; after they land the contacts dissipate it.
// Exit status 1 unless these hold and the observer was called at its steps.
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/run/runner.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

namespace tl = talus;

using paper_contact = tl::contact::model<tl::contact::hertz_viscoelastic, tl::contact::viscous_coulomb>;
using pile = tl::simulation<tl::space2, paper_contact, tl::integrate::verlet_implicit_friction, tl::boundary::box_walls,
                            tl::drive::none>;

/// The observer: the kinetic and the potential energy every `every` steps (and at the last step).
struct energy_recorder {
    std::uint64_t every;
    double g;
    std::vector<double> time{}, kinetic{}, potential{};

    tl::run::schedule when() const { return tl::run::schedule::every_n(every); }
    template <class Simulation>
    void operator()(const Simulation& sim) {
        const auto& p = sim.particles();
        double height = 0.0;  // sum of m y
        for (std::size_t i = 0; i < p.size(); ++i) height += p.mass[i] * p.position[i].y();
        time.push_back(sim.time());
        kinetic.push_back(sim.kinetic_energy());
        potential.push_back(g * height);
    }
    double total(std::size_t k) const { return kinetic[k] + potential[k]; }
    template <class Simulation>
    void finish(const Simulation& sim) {  // optional hook: once, after the last step
        std::printf("recorded %zu energies up to t = %.2f s\n", time.size(), sim.time());
    }
};

int main() {
    const tl::material glass{"glass", 5e6, 0.45, 2500.0};
    const double d = 0.01, width = 20 * d;
    pile sim({glass}, tl::pair_table<paper_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
             tl::boundary::box_walls(0.0, width, 0.0));
    const double g = 9.81;
    sim.gravity() = Eigen::Vector2d(0.0, -g);

    // 60 discs on a loose lattice (gaps of at least 0.1 d): they fall together until the lowest land.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> size(0.8, 1.2);
    double mass = 0.0;
    for (int k = 0; k < 60; ++k) {
        const double r = 0.5 * d * size(rng);
        sim.particles().add({(k % 15 + 0.75) * 1.3 * d, (k / 15 + 0.75) * 1.3 * d}, r, glass.density, 0,
                            tl::body_model{});
        mass += sim.particles().mass[static_cast<std::size_t>(k)];
    }
    const double dt = 1e-5;
    const std::uint64_t steps = 150000, every = 1000;  // 1.5 s, the energies every 0.01 s
    sim.initialize(dt);

    energy_recorder energy{every, g};
    tl::run::run_to(sim, steps, {}, energy);  // options: checkpoints, progress (none here)

    // Called at steps 0, 1000, ..., 150000.
    bool ok = energy.time.size() == steps / every + 1;
    // Free fall up to t = 0.02 s (the lowest discs land at about 0.03 s).
    for (std::size_t k = 1; k <= 2; ++k) {
        const double t = energy.time[k], expected = 0.5 * mass * g * g * t * t;
        const double error = std::abs(energy.kinetic[k] - expected) / expected;
        const double drift = std::abs(energy.total(k) - energy.total(0)) / energy.total(0);
        std::printf(
            "t = %.2f s: kinetic energy %.6g J, (1/2) M g^2 t^2 = %.6g J (relative difference %.1e); total drifted %.1e\n",
            t, energy.kinetic[k], expected, error, drift);
        ok = ok && error < 1e-9 && drift < 1e-9;
    }
    // Then the contacts dissipate: the total falls well below its start.
    const std::size_t last = energy.time.size() - 1;
    const double lost = 1.0 - energy.total(last) / energy.total(0);
    std::printf("t = %.2f s: total %.4g J, %.1f %% of the start's lost\n", energy.time[last], energy.total(last),
                100.0 * lost);
    ok = ok && lost > 0.05;
    std::printf("%s\n", ok ? "the pile fell freely, then dissipated energy" : "UNEXPECTED energy record");
    return ok ? 0 : 1;
}
