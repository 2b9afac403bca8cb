// variants: the paper's experiment with the integrator and the tangential law swapped at compile
// time (Gear vs odeint's RK4 vs verlet-implicit-friction; viscous-Coulomb vs Cundall-Strack), one
// table of initial rise rates.
// Each variant is one alias of talus::intruder::intruder_simulation; docs/figures/science/README.md, "Variants".

#include <talus/integrate/odeint.hpp>
#include <talus/intruder.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <CLI/CLI.hpp>
#include "../common/command_line.hpp"  // one-line refusals
#include "../common/openmp_waits.hpp"
#include "../common/output_paths.hpp"  // --bed and --out checked before any run
#include "../common/time_step_check.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace intruder = talus::intruder;
namespace tc = talus::contact;
namespace ti = talus::integrate;
using talus::io::format_number;

using cundall_contact = tc::model<tc::hertz_viscoelastic, tc::cundall_strack>;
using gear_viscous = intruder::intruder_simulation<intruder::paper_contact, ti::gear<>>;  // the paper's
using rk4_viscous = intruder::intruder_simulation<intruder::paper_contact, ti::odeint_rk4>;
using gear_cundall = intruder::intruder_simulation<cundall_contact, ti::gear<>>;
using rk4_cundall = intruder::intruder_simulation<cundall_contact, ti::odeint_rk4>;
using implicit_viscous = intruder::implicit_friction_simulation;  // viscous-Coulomb only (a law it can solve)
static_assert(std::is_same_v<gear_viscous, intruder::paper_simulation>);

struct row {
    std::string integrator, tangential;
    double dt;
    intruder::run_result result;
};

template <class Simulation>
row run_variant(const char* integrator, const char* tangential, const intruder::constants& ph, const intruder::bed& b,
                const intruder::run_settings& spec, bool quiet) {
    if (!quiet) std::fprintf(stderr, "variants: running %s + %s at dt = %g s ...\n", integrator, tangential, spec.dt);
    return {integrator, tangential, spec.dt, intruder::run_experiment<Simulation>(ph, b, spec)};
}

int main(int argc, char** argv) {
    CLI::App app{
        "The oscillating intruder with Gear vs odeint RK4 and viscous-Coulomb vs Cundall-Strack tangential "
        "forces (compile-time variants); prints the initial rise rate of each.",
        "variants"};
    intruder::constants ph;
    intruder::bed_spec bed_spec;
    bed_spec.particles = 400;
    bed_spec.width = 30;
    bed_spec.depth = 7;
    bed_spec.intruder_x = 6;
    intruder::run_settings spec;
    spec.amplitude = 2.0;
    spec.frequency = 5.0;
    spec.duration = 0.3;
    spec.dt = 5e-7;
    std::string bed_file, out;
    long long particles = 400, threads = 1;
    bool quiet = false, force = false;
    app.add_option("--bed", bed_file, "a settled bed (LAMMPS data file); default: prepare a small one");
    app.add_option("--particles", particles, "discs of the bed prepared without --bed (default 400)");
    app.add_option("--amplitude", spec.amplitude, "A [m/s] (default 2, the paper's test set (i))");
    app.add_option("--frequency", spec.frequency, "f [Hz] (default 5)");
    app.add_option("--duration", spec.duration, "simulated time [s] (default 0.3)");
    app.add_option("--dt", spec.dt, "time step of the Gear and RK4 variants [s] (default 5e-7)");
    double implicit_dt = 0.0;
    auto* o_implicit_dt =
        app.add_option(
               "--implicit-dt", implicit_dt,
               "time step of the verlet-implicit variant [s] (default 2e-5 up to A = 1 m/s, 1.75e-5 up to 2 m/s, 1e-5 above)")
            ->check(talus_programs::positive_number);
    app.add_option("--initial-window", spec.initial_window, "initial rise rate over t <= this [s] (default 1.5)");
    app.add_option("--tangential-stiffness", ph.tangential_stiffness, "k_t of Cundall-Strack [N/m] (default 1e3)");
    app.add_option("--threads", threads,
                   "worker threads of each run and of the bed preparation (default 1; results do not depend on it)");
    app.add_option("--out", out, "also write the table to this CSV file (default: none)");
    app.add_flag("--quiet", quiet, "no progress lines");
    app.add_flag("--force", force, "run a --dt the time-step check refuses (warned)");
    talus_programs::add_version_flag(app, "variants");
    if (const auto code = talus_programs::parse_or_exit_code(app, argc, argv, "variants")) return *code;
    try {
        talus::require_integer_in_range("--particles", particles, 1, 1'000'000);
        talus::require_integer_in_range("--threads", threads, 1, 1024);
        bed_spec.particles = static_cast<std::size_t>(particles);
        spec.threads = bed_spec.threads = static_cast<int>(threads);
        bed_spec.check_dt = std::min(bed_spec.check_dt, spec.dt);
        spec.validate();
        ph.validate();
        intruder::bed b;
        if (!bed_file.empty()) talus_programs::check_input_file("--bed", bed_file);
        if (!out.empty()) talus_programs::check_output_file("--out", out);
        talus_programs::prefer_bounded_spinning(spec.threads, argv);  // before any work
        if (!bed_file.empty()) {
            b = intruder::load_bed(bed_file);
        } else {
            if (!quiet) std::fprintf(stderr, "variants: preparing a bed of %zu discs ...\n", bed_spec.particles);
            b = intruder::prepare_bed<intruder::paper_simulation>(ph, bed_spec).first;
        }
        intruder::check_stroke(b, ph, spec);
        intruder::run_settings implicit_spec = spec;
        implicit_spec.dt = o_implicit_dt->count() ? implicit_dt : talus_programs::implicit_friction_dt(spec.amplitude);
        implicit_spec.validate();
        // Every variant's step is checked on the bed (Gear and RK4 share --dt; the Cundall-Strack
        // contacts last as long as the paper's), before any runs.
        auto notes = talus_programs::check_time_step<gear_viscous>(ph, b, spec.dt, spec.amplitude, force);
        try {
            for (auto& note :
                 talus_programs::check_time_step<implicit_viscous>(ph, b, implicit_spec.dt, spec.amplitude, force))
                notes.push_back("--implicit-dt: " + note);
        } catch (const talus::invalid_parameter& e) {  // the check names --dt; here it is --implicit-dt
            throw talus::invalid_parameter("--implicit-dt", std::string(e.what()).substr(e.parameter().size() + 2));
        }
        for (const auto& note : notes) std::fprintf(stderr, "variants: %s\n", note.c_str());
        std::vector<row> rows;
        rows.push_back(run_variant<gear_viscous>("gear6", "viscous_coulomb", ph, b, spec, quiet));
        rows.push_back(run_variant<rk4_viscous>("odeint_rk4", "viscous_coulomb", ph, b, spec, quiet));
        rows.push_back(run_variant<gear_cundall>("gear6", "cundall_strack", ph, b, spec, quiet));
        rows.push_back(run_variant<rk4_cundall>("odeint_rk4", "cundall_strack", ph, b, spec, quiet));
        rows.push_back(
            run_variant<implicit_viscous>("verlet-implicit", "viscous_coulomb", ph, b, implicit_spec, quiet));
        const double d = ph.mean_diameter;
        std::ostringstream csv;
        csv << "integrator,tangential,amplitude,frequency,dt,duration,particles,initial_rise_rate,final_rise,status,wall_time\n";
        std::printf("A = %s m/s, f = %s Hz, %s s, %zu discs\n", format_number(spec.amplitude).c_str(),
                    format_number(spec.frequency).c_str(), format_number(spec.duration).c_str(),
                    b.particles.size() - 1);
        std::printf("%-15s %-16s %8s %18s %14s %-16s %8s\n", "integrator", "tangential", "dt [s]", "initial rate [d/s]",
                    "final rise [d]", "status", "wall [s]");
        for (const auto& r : rows) {
            const auto& a = r.result.analysis;
            std::printf("%-15s %-16s %8.2g %18.4f %14.4f %-16s %8.1f\n", r.integrator.c_str(), r.tangential.c_str(),
                        r.dt, a.initial_rise_rate / d, a.final_rise / d,
                        std::string(intruder::to_string(a.status)).c_str(), r.result.wall_seconds);
            csv << r.integrator << ',' << r.tangential << ',' << format_number(spec.amplitude) << ','
                << format_number(spec.frequency) << ',' << format_number(r.dt) << ',' << format_number(spec.duration)
                << ',' << b.particles.size() - 1 << ',' << format_number(a.initial_rise_rate) << ','
                << format_number(a.final_rise) << ',' << intruder::to_string(a.status) << ','
                << format_number(r.result.wall_seconds) << "\n";
        }
        if (!out.empty()) talus::io::write_file_atomically(out, csv.str());
        return 0;
    } catch (const talus::invalid_parameter& e) {
        std::cerr << "variants: " << talus_programs::with_flag(app, e) << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "variants: error: " << e.what() << "\n";
        return 1;
    }
}
