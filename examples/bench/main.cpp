// bench: throughput of the paper's model (Gear, viscoelastic Hertz + viscous-Coulomb, walls,
// gravity) on a saved bed, for the side-by-side comparison with LAMMPS (tools/bench-vs-lammps).
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/core/spatial_sort.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/io/lammps_data.hpp>
#include <talus/simulation.hpp>

#include "../common/command_line.hpp"  // one-line refusals
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <iostream>

using paper_contact = talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::viscous_coulomb>;
using paper_bed = talus::simulation<talus::space2, paper_contact, talus::integrate::gear<>, talus::boundary::box_walls,
                                    talus::drive::none>;

/// Scaling beds from one settled bed: K side-by-side copies (the inner walls removed), or the left
/// fraction F with the right wall moved in. Both keep the settled structure.
static void resize_bed(talus::io::lammps_data& data, int replicate, double fraction) {
    const double width = data.upper[0] - data.lower[0];
    if (fraction < 1.0) {
        const double cut = data.lower[0] + fraction * width;
        std::erase_if(data.atoms, [cut](const talus::io::lammps_atom& a) { return a.position.x() + 0.5 * a.diameter > cut; });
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

int main(int argc, char** argv) {
    CLI::App app{"bench: particle-steps per second of the paper's model on a saved bed"};
    std::string bed;
    long steps = 5000;
    double dt = 1e-6;
    int threads = 1;
    bool sort = true;
    int replicate = 1;
    double skin = 1e-3;
    double fraction = 1.0;
    app.add_option("--bed", bed, "LAMMPS data file (as written by intruder --save-bed)")->required()->check(CLI::ExistingFile);
    app.add_option("--steps", steps, "time steps to time")->check(talus_programs::positive_number);
    app.add_option("--dt", dt, "time step [s]")->check(talus_programs::positive_number);
    app.add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 1024));
    app.add_flag("!--no-sort", sort, "keep the file's particle order (no spatial sort)");
    app.add_option("--skin", skin, "Verlet-list skin [m]")->check(talus_programs::positive_number);
    app.add_option("--replicate", replicate, "tile the bed K times side by side (scaling runs)")->check(CLI::Range(1, 64));
    app.add_option("--fraction", fraction, "keep the left fraction F of the bed, wall moved in (scaling runs)")
        ->check(CLI::Range(1e-3, 1.0));
    if (const auto code = talus_programs::parse_or_exit_code(app, argc, argv, "bench")) return *code;
    try {
        auto data = talus::io::read_lammps_data(bed);
        resize_bed(data, replicate, fraction);
        // The paper's materials: glass bed discs, hollow-glass intruder, glass walls.
        std::vector<talus::material> materials{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};
        talus::pair_table<paper_contact::pair_parameters> table(2);
        paper_contact::pair_parameters bed_bed{{1.5e-6}, {10.0, 0.3}}, intruder_bed{{1.5e-6}, {10.0, 0.4}};
        table.set(0, 0, bed_bed);
        table.set(0, 1, intruder_bed);
        table.set(1, 1, intruder_bed);
        paper_bed sim(materials, table, talus::boundary::box_walls(data.lower[0], data.upper[0], data.lower[1], 0),
                      talus::drive::none{}, talus::neighbor::verlet_list(skin));
        talus::io::append_particles(data, sim.particles(), {0, 1});
        data = {};  // the file's copy is not part of the simulation's memory
        if (sort) talus::sort_spatially(sim.particles(), 2.0 * sim.particles().max_radius());
        sim.set_threads(threads);
        sim.initialize(dt);
        sim.run(std::min<long>(steps / 10 + 1, 200));  // warm-up: first neighbour build, caches
        // CPU time of the process over the timed steps too: on a shared machine it is far less
        // sensitive to other jobs than wall time (it excludes the time the process waits for a core).
        const auto cpu_now = [] {
            timespec t{};
            clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
            return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
        };
        const double cpu_start = cpu_now();
        const auto start = std::chrono::steady_clock::now();
        sim.run(static_cast<std::uint64_t>(steps));
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double cpu_seconds = cpu_now() - cpu_start;
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        const double n = static_cast<double>(sim.particles().size());
        std::printf("particles=%zu\nsteps=%ld\nthreads=%d\nseconds=%.6g\ncontacts=%zu\nneighbour_builds=%zu\n",
                    sim.particles().size(), steps, threads, seconds, sim.contacts().size(), sim.neighbors().build_count());
        // FNV-1a over the final state's bits: equal hashes mean bit-identical runs (thread counts, builds).
        std::uint64_t hash = 1469598103934665603ull;
        const auto mix = [&hash](const auto& array) {
            const auto* bytes = reinterpret_cast<const unsigned char*>(array.data());
            for (std::size_t b = 0; b < array.size() * sizeof(array[0]); ++b) hash = (hash ^ bytes[b]) * 1099511628211ull;
        };
        const auto& p = sim.particles();
        mix(p.position), mix(p.velocity), mix(p.angle), mix(p.angular_velocity), mix(p.force), mix(p.torque);
        std::printf("state_hash=%016llx\n", static_cast<unsigned long long>(hash));
        std::printf("peak_rss_kib=%ld\nrss_bytes_per_particle=%.1f\n", usage.ru_maxrss, usage.ru_maxrss * 1024.0 / n);
        std::printf("cpu_seconds=%.6g\nparticle_steps_per_cpu_s=%.6g\n", cpu_seconds,
                    n * static_cast<double>(steps) / cpu_seconds);
        std::printf("particle_steps_per_s=%.6g\n", n * static_cast<double>(steps) / seconds);
    } catch (const std::exception& e) {
        std::cerr << "bench: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
