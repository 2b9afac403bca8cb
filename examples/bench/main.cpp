// bench: throughput of the paper's model (viscoelastic Hertz + viscous-Coulomb, walls, gravity;
// Gear or --integrator verlet-implicit) on a saved bed, for the side-by-side comparison with
// LAMMPS (tools/bench-vs-lammps) and the time-to-solution table (docs/performance.md).
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/core/spatial_sort.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/integrate/odeint.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/io/lammps_data.hpp>

#include <sys/resource.h>
#include <time.h>
#include <CLI/CLI.hpp>
#include "../common/command_line.hpp"  // one-line refusals
#include "../common/openmp_waits.hpp"  // several threads: bounded spinning, passive waits on a busy machine

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <type_traits>
#include <utility>

using paper_contact = talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::viscous_coulomb>;
template <class Integrator, class Driver>
using paper_bed = talus::simulation<talus::space2, paper_contact, Integrator, talus::boundary::box_walls, Driver>;

/// Scaling beds from one settled bed: K side-by-side copies (the inner walls removed), or the left
/// fraction F with the right wall moved in. Both keep the settled structure.
static void resize_bed(talus::io::lammps_data& data, int replicate, double fraction) {
    const double width = data.upper[0] - data.lower[0];
    if (fraction < 1.0) {
        const double cut = data.lower[0] + fraction * width;
        std::erase_if(data.atoms,
                      [cut](const talus::io::lammps_atom& a) { return a.position.x() + 0.5 * a.diameter > cut; });
        data.upper[0] = cut;
    }
    const std::size_t n = data.atoms.size();
    const double tile = data.upper[0] - data.lower[0];
    for (int k = 1; k < replicate; ++k)
        for (std::size_t i = 0; i < n; ++i) {
            auto a = data.atoms[i];
            a.id = static_cast<std::uint32_t>(data.atoms.size() + 1);
            a.position.x() += k * tile;
            data.atoms.push_back(a);
        }
    data.upper[0] = data.lower[0] + replicate * tile;
}

struct bench_settings {
    std::string bed;
    long steps = 5000;
    double dt = 1e-6;
    int threads = 1;
    bool sort = true;
    int replicate = 1;
    double skin = 1e-3;
    double fraction = 1.0;
    double amplitude = 0.0;  ///< the intruder (the bed's type-2 atom) driven at v_x = A sin(2 pi f t); 0: at rest
    double frequency = 5.0;
};

/// The bench on one integrator; Driver: drive::none (the bed at rest) or drive::oscillating.
template <class Integrator, class Driver>
int run(const bench_settings& b) {
    auto data = talus::io::read_lammps_data(b.bed);
    resize_bed(data, b.replicate, b.fraction);
    // The paper's materials: glass bed discs, hollow-glass intruder, glass walls.
    std::vector<talus::material> materials{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};
    talus::pair_table<paper_contact::pair_parameters> table(2);
    paper_contact::pair_parameters bed_bed{{1.5e-6}, {10.0, 0.3}}, intruder_bed{{1.5e-6}, {10.0, 0.4}};
    table.set(0, 0, bed_bed);
    table.set(0, 1, intruder_bed);
    table.set(1, 1, intruder_bed);
    paper_bed<Integrator, Driver> sim(materials, table,
                                      talus::boundary::box_walls(data.lower[0], data.upper[0], data.lower[1], 0),
                                      Driver{}, talus::neighbor::verlet_list(b.skin));
    talus::io::append_particles(data, sim.particles(), {0, 1});
    data = {};  // the file's copy is not part of the simulation's memory
    if (b.sort) talus::sort_spatially(sim.particles(), 2.0 * sim.particles().max_radius());
    if constexpr (!std::is_same_v<Driver, talus::drive::none>) {
        const auto& material = sim.particles().material;
        const auto intruder = std::find(material.begin(), material.end(), std::uint16_t{1});
        if (intruder == material.end())
            throw talus::invalid_parameter("amplitude", "the bed has no intruder (atom type 2) to drive");
        sim.driver() = talus::drive::oscillating(static_cast<std::size_t>(intruder - material.begin()), 0,
                                                 talus::drive::sinusoid{b.amplitude, b.frequency});
    }
    sim.set_threads(b.threads);
    sim.initialize(b.dt);
    sim.run(std::min<long>(b.steps / 10 + 1, 200));  // warm-up: first neighbour build, caches
    // CPU time of the process over the timed steps too: on a shared machine it is far less
    // sensitive to other jobs than wall time (it excludes the time the process waits for a core).
    const auto cpu_now = [] {
        timespec t{};
        clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
        return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
    };
    const std::size_t builds_before = sim.neighbors().build_count();
    // Kinetic energy per particle, translational and rotational (the rest check of an undriven
    // bed): the largest of the samples every 1,000 steps and the last.
    const auto kinetic = [&sim] {
        const auto& p = sim.particles();
        double translational = 0.0, rotational = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            translational += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
            if (p.inverse_inertia[i] > 0.0)
                rotational += 0.5 * p.angular_velocity[i] * p.angular_velocity[i] / p.inverse_inertia[i];
        }
        const double n = static_cast<double>(p.size());
        return std::pair{translational / n, rotational / n};
    };
    double most_translational = 0.0, most_rotational = 0.0;
    const double cpu_start = cpu_now();
    const auto start = std::chrono::steady_clock::now();
    for (long done = 0; done < b.steps;) {
        const long chunk = std::min<long>(1000, b.steps - done);
        sim.run(static_cast<std::uint64_t>(chunk));
        done += chunk;
        const auto [translational, rotational] = kinetic();
        most_translational = std::max(most_translational, translational);
        most_rotational = std::max(most_rotational, rotational);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double cpu_seconds = cpu_now() - cpu_start;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double n = static_cast<double>(sim.particles().size());
    std::printf(
        "integrator=%s\ndt=%.6g\namplitude=%.6g\nfrequency=%.6g\nparticles=%zu\nsteps=%ld\nthreads=%d\nseconds=%.6g\ncontacts=%zu\nneighbour_builds=%zu\n",
        std::string(Integrator::name()).c_str(), b.dt, b.amplitude, b.frequency, sim.particles().size(), b.steps,
        b.threads, seconds, sim.contacts().size(), sim.neighbors().build_count() - builds_before);
    std::printf("omp_waits=%s\n", talus_programs::omp_waits().c_str());
    if constexpr (requires { sim.integrator().statistics(); }) {
        const auto& st = sim.integrator().statistics();
        std::printf("friction_sweeps_mean=%.3g\nfriction_sweeps_most=%u\nfriction_unconverged_steps=%llu\n",
                    st.mean_sweeps(), st.most_sweeps, static_cast<unsigned long long>(st.unconverged_steps));
    }
    // FNV-1a over the final state's bits: equal hashes mean bit-identical runs (thread counts, builds).
    // Its start is not FNV's offset basis (a digit short), kept so that recorded hashes stay comparable.
    std::uint64_t hash = 1469598103934665603ull;
    const auto mix = [&hash](const auto& array) {
        hash = talus::fnv1a64({reinterpret_cast<const char*>(array.data()), array.size() * sizeof(array[0])}, hash);
    };
    const auto& p = sim.particles();
    mix(p.position), mix(p.velocity), mix(p.angle), mix(p.angular_velocity), mix(p.force), mix(p.torque);
    std::printf("state_hash=%016llx\n", static_cast<unsigned long long>(hash));
    std::printf("peak_rss_kib=%ld\nrss_bytes_per_particle=%.1f\n", usage.ru_maxrss, usage.ru_maxrss * 1024.0 / n);
    const auto [final_translational, final_rotational] = kinetic();
    std::printf(
        "kinetic_energy_per_particle_translational=%.3g\nkinetic_energy_per_particle_rotational=%.3g\n"
        "kinetic_energy_per_particle_translational_max=%.3g\nkinetic_energy_per_particle_rotational_max=%.3g\n",
        final_translational, final_rotational, most_translational, most_rotational);
    // What a user plans with: simulated seconds per hour of wall (and of CPU) time.
    std::printf("simulated_s_per_wall_hour=%.6g\nsimulated_s_per_cpu_hour=%.6g\n",
                3600.0 * b.dt * static_cast<double>(b.steps) / seconds,
                3600.0 * b.dt * static_cast<double>(b.steps) / cpu_seconds);
    std::printf("cpu_seconds=%.6g\nparticle_steps_per_cpu_s=%.6g\n", cpu_seconds,
                n * static_cast<double>(b.steps) / cpu_seconds);
    std::printf("particle_steps_per_s=%.6g\n", n * static_cast<double>(b.steps) / seconds);
    return 0;
}

int main(int argc, char** argv) {
    CLI::App app{"bench: particle-steps per second of the paper's model on a saved bed", "bench"};
    bench_settings b;
    std::string integrator = "gear";
    app.add_option("--bed", b.bed, "LAMMPS data file (as written by intruder --save-bed)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--steps", b.steps, "time steps to time")
        ->check(talus_programs::positive_number)
        ->capture_default_str();
    auto* o_dt =
        app.add_option(
               "--dt", b.dt,
               "time step [s] (default 1e-6 for gear; verlet-implicit: 2e-5 up to --amplitude 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above)")
            ->check(talus_programs::positive_number);
    app.add_option("--integrator", integrator,
                   std::string(talus_programs::integrator_help) +
                       "; or rk4 (Boost.Odeint's, stable up to 2.785 / lambda: 9e-6 s here)")
        ->check(CLI::IsMember({"gear", "verlet-implicit", "rk4"}))
        ->capture_default_str();
    app.add_option("--threads", b.threads, "worker threads")->check(CLI::Range(1, 1024))->capture_default_str();
    app.add_flag("!--no-sort", b.sort, "keep the file's particle order (no spatial sort)");
    app.add_option("--skin", b.skin, "Verlet-list skin [m]")
        ->check(talus_programs::positive_number)
        ->capture_default_str();
    app.add_option("--replicate", b.replicate, "tile the bed K times side by side (scaling runs)")
        ->check(CLI::Range(1, 64))
        ->capture_default_str();
    app.add_option("--amplitude", b.amplitude,
                   "drive the intruder at v_x = A sin(2 pi f t) [m/s] (default 0: the bed at rest)")
        ->capture_default_str();
    app.add_option("--frequency", b.frequency, "f of the drive [Hz]")
        ->check(talus_programs::positive_number)
        ->capture_default_str();
    app.add_option("--fraction", b.fraction, "keep the left fraction F of the bed, wall moved in (scaling runs)")
        ->check(CLI::Range(1e-3, 1.0))
        ->capture_default_str();
    talus_programs::add_version_flag(app, "bench");
    if (const auto code = talus_programs::parse_or_exit_code(app, argc, argv, "bench")) return *code;
    talus_programs::prefer_bounded_spinning(b.threads, argv);  // the waits are printed (omp_waits=)
    if (integrator == "verlet-implicit" && o_dt->count() == 0) b.dt = talus_programs::implicit_friction_dt(b.amplitude);
    try {
        namespace ti = talus::integrate;
        namespace td = talus::drive;
        if (integrator == "verlet-implicit")
            return b.amplitude != 0.0 ? run<ti::verlet_implicit_friction, td::oscillating>(b)
                                      : run<ti::verlet_implicit_friction, td::none>(b);
        if (integrator == "rk4")
            return b.amplitude != 0.0 ? run<ti::odeint_rk4, td::oscillating>(b) : run<ti::odeint_rk4, td::none>(b);
        return b.amplitude != 0.0 ? run<ti::gear<>, td::oscillating>(b) : run<ti::gear<>, td::none>(b);
    } catch (const std::exception& e) {
        std::cerr << "bench: " << e.what() << "\n";
        return 2;
    }
}
