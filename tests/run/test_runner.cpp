// run/runner.hpp against plain sim.run(n): observers at any steps leave the final bits as an
// unobserved run's; each observer is called at exactly its steps; a stopped or killed run resumed
// from its checkpoint ends bit-identical, its observers' state included; a checkpoint of another
// run is ignored; a blow-up saves the last good state; the general observers write their files.
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace talus;
namespace fs = std::filesystem;

namespace {

using shaken_contact = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
template <class Integrator = integrate::gear<>>
using shaken_box = simulation<space2, shaken_contact, Integrator, boundary::box_walls, drive::oscillating>;

/// A pile of 40 discs in a box, particle 0 shaken along x; every call gives the same state.
template <class Sim = shaken_box<>>
Sim make_pile() {
    const material glass{"glass", 5e6, 0.45, 2500.0};
    Sim sim({glass}, pair_table<shaken_contact::pair_parameters>(1, {{1.5e-6}, {10.0, 0.5}}),
            boundary::box_walls(0.0, 0.1, 0.0), drive::oscillating(0, 0, drive::sinusoid{0.2, 20.0, 0.0}));
    sim.gravity() = Eigen::Vector2d(0.0, -9.81);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> size(0.4, 0.6);
    sim.particles().add({0.05, 0.012}, 0.012, 1000.0, 0, body_model{});
    for (int k = 0; k < 40; ++k)
        sim.particles().add({(k % 8 + 0.6) * 0.012, 0.03 + (k / 8) * 0.012}, 0.01 * size(rng), 2500.0, 0, body_model{});
    sim.initialize(5e-7);
    return sim;
}

template <class Sim>
bool same_bits(const Sim& a, const Sim& b) {
    const auto& p = a.particles();
    const auto& q = b.particles();
    return p.size() == q.size() && a.time() == b.time() && a.step_count() == b.step_count() &&
           std::memcmp(p.position.data(), q.position.data(), p.size() * sizeof(p.position[0])) == 0 &&
           std::memcmp(p.velocity.data(), q.velocity.data(), p.size() * sizeof(p.velocity[0])) == 0 &&
           std::memcmp(p.angular_velocity.data(), q.angular_velocity.data(), p.size() * sizeof(double)) == 0;
}

/// Records the steps it is called at and the shaken disc's x there; that record is its checkpoint state.
struct step_recorder {
    run::schedule plan;
    std::vector<std::uint64_t> steps{};
    std::vector<double> x{};
    run::schedule when() const { return plan; }
    template <class Sim>
    void operator()(const Sim& sim) {
        steps.push_back(sim.step_count());
        x.push_back(sim.particles().position[0].x());
    }
    void save(io::checkpoint_extra& e) const {
        e.put("test.steps", steps);
        e.put("test.x", x);
    }
    void load(const io::checkpoint_extra& e) {
        steps = e.get_vector<std::uint64_t>("test.steps");
        x = e.get_vector<double>("test.x");
    }
};

/// Throws once the run has passed `after` steps: a killed process.
struct kill_after {
    std::uint64_t after;
    run::schedule when() const { return run::schedule::after_every_chunk(); }
    template <class Sim>
    void operator()(const Sim& sim) const {
        if (sim.step_count() > after) throw std::runtime_error("killed");
    }
};

struct scratch_dir {
    fs::path path;
    explicit scratch_dir(const std::string& name) : path(fs::path(TALUS_BINARY_DIR) / "test_runner_scratch" / name) {
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~scratch_dir() {
        std::error_code ignored;
        fs::remove_all(path, ignored);
    }
};

std::vector<std::uint64_t> multiples(std::uint64_t every, std::uint64_t last, bool and_last) {
    std::vector<std::uint64_t> out;
    for (std::uint64_t s = 0; s <= last; s += every) out.push_back(s);
    if (and_last && out.back() != last) out.push_back(last);
    return out;
}

constexpr std::uint64_t steps = 2500;

}  // namespace

TEST_CASE("observers at any steps: the final bits of an unobserved run, each called at exactly its steps") {
    auto plain = make_pile();
    plain.run(steps);

    auto observed = make_pile();
    step_recorder every_7{run::schedule::every_n(7)}, every_300{run::schedule::every_n(300, false)},
        listed{run::schedule::at_steps({0, 1, 999, 1001, 2499})}, chunks{run::schedule::after_every_chunk()};
    std::vector<std::uint64_t> progress;
    run::options opt;
    opt.max_chunk = 100;
    opt.progress = [&](double, std::uint64_t step, std::uint64_t last) {
        CHECK(last == steps);
        progress.push_back(step);
    };
    const run::report r = run::run_to(observed, steps, opt, every_7, every_300, listed, chunks);
    CHECK(same_bits(plain, observed));
    CHECK(r.first_step == 0);
    CHECK(r.last_step == steps);

    CHECK(every_7.steps == multiples(7, steps, true));
    CHECK(every_300.steps == multiples(300, steps, false));
    CHECK(listed.steps == std::vector<std::uint64_t>{0, 1, 999, 1001, 2499});
    // After every chunk, not at the start; chunks end at every other observer's step and are at
    // most max_chunk long.
    REQUIRE(!chunks.steps.empty());
    CHECK(chunks.steps.front() == 1);
    CHECK(chunks.steps.back() == steps);
    for (std::size_t k = 1; k < chunks.steps.size(); ++k) CHECK(chunks.steps[k] - chunks.steps[k - 1] <= 100);
    for (const auto* o : {&every_7, &every_300, &listed})
        for (std::uint64_t s : o->steps)
            if (s != 0) CHECK(std::find(chunks.steps.begin(), chunks.steps.end(), s) != chunks.steps.end());
    // Progress at the start and after every chunk.
    REQUIRE(progress.size() == chunks.steps.size() + 1);
    CHECK(progress.front() == 0);
    CHECK(std::equal(chunks.steps.begin(), chunks.steps.end(), progress.begin() + 1));
}

TEST_CASE("a stopped run and a killed run resume from their checkpoints and end bit-identical") {
    const scratch_dir dir("resume");
    auto whole = make_pile();
    step_recorder whole_record{run::schedule::every_n(50)};
    run::run_to(whole, steps, {}, whole_record);

    run::options opt;
    opt.checkpoint.file = dir.path / "run.checkpoint";
    opt.checkpoint.every = 400;
    opt.checkpoint.resume = true;
    opt.checkpoint.remove_at_end = true;
    opt.checkpoint.fingerprint = "pile 1";

    SUBCASE("stop request: saved where it stopped") {
        int asked = 0;
        run::options stopping = opt;
        stopping.checkpoint.stop_requested = [&] { return ++asked == 20; };  // at the 20th chunk end: step 1000
        auto first = make_pile();
        step_recorder record{run::schedule::every_n(50)};
        try {
            run::run_to(first, steps, stopping, record);
            FAIL("the run did not stop");
        } catch (const run::stopped& e) {
            CHECK(e.steps == 1000);
            CHECK(e.steps == first.step_count());
        }
        REQUIRE(fs::exists(opt.checkpoint.file));
        auto second = make_pile();
        step_recorder resumed{run::schedule::every_n(50)};
        const run::report r = run::run_to(second, steps, opt, resumed);
        CHECK(r.first_step == 1000);
        CHECK(same_bits(whole, second));
        CHECK(resumed.steps == whole_record.steps);
        CHECK(resumed.x == whole_record.x);
        CHECK_FALSE(fs::exists(opt.checkpoint.file));  // removed on completion
    }
    SUBCASE("killed at step 1150: resumes at 800, the last checkpoint") {
        auto first = make_pile();
        step_recorder record{run::schedule::every_n(50)};
        CHECK_THROWS_WITH(run::run_to(first, steps, opt, record, kill_after{1150}), "killed");
        auto second = make_pile();
        step_recorder resumed{run::schedule::every_n(50)};
        const run::report r = run::run_to(second, steps, opt, resumed);
        CHECK(r.first_step == 800);
        CHECK(same_bits(whole, second));
        CHECK(resumed.steps == whole_record.steps);
        CHECK(resumed.x == whole_record.x);
    }
    SUBCASE("a checkpoint of another run is ignored: the run starts at step 0") {
        auto first = make_pile();
        step_recorder record{run::schedule::every_n(50)};
        CHECK_THROWS(run::run_to(first, steps, opt, record, kill_after{900}));
        run::options other = opt;
        other.checkpoint.fingerprint = "pile 2";
        auto second = make_pile();
        step_recorder fresh{run::schedule::every_n(50)};
        const run::report r = run::run_to(second, steps, other, fresh);
        CHECK(r.first_step == 0);
        CHECK(same_bits(whole, second));
        CHECK(fresh.steps == whole_record.steps);
    }
}

TEST_CASE("the program's own resume: load_observers, then run_to with resumed set, skips the calls at that step") {
    const scratch_dir dir("program-resume");
    auto whole = make_pile();
    step_recorder whole_record{run::schedule::every_n(100)};
    run::run_to(whole, steps, {}, whole_record);

    run::options opt;
    opt.checkpoint.file = dir.path / "run.checkpoint";
    opt.checkpoint.every = 1000;
    opt.checkpoint.keep_wall_seconds = false;
    auto first = make_pile();
    step_recorder record{run::schedule::every_n(100)};
    CHECK_THROWS(run::run_to(first, steps, opt, record, kill_after{1500}));

    auto second = make_pile();
    step_recorder resumed{run::schedule::every_n(100)};
    run::load_observers(io::load_checkpoint(second, opt.checkpoint.file), resumed);
    CHECK(second.step_count() == 1000);
    opt.resumed = true;
    run::run_to(second, steps, opt, resumed);
    CHECK(same_bits(whole, second));
    CHECK(resumed.steps == whole_record.steps);  // step 1000 once
}

TEST_CASE("a checkpoint the simulation cannot write is refused in one line, and a blow-up keeps the last good state") {
    const scratch_dir dir("refusal");
    using verlet_box = shaken_box<integrate::odeint_velocity_verlet>;
    static_assert(!io::checkpointable_simulation<verlet_box>);
    auto verlet = make_pile<verlet_box>();
    run::options opt;
    opt.checkpoint.file = dir.path / "run.checkpoint";
    opt.checkpoint.every = 100;
    CHECK_THROWS_WITH_AS(run::run_to(verlet, 200, opt), doctest::Contains("no checkpoint support"), invalid_parameter);
    CHECK(verlet.step_count() == 0);
    CHECK_FALSE(fs::exists(opt.checkpoint.file));

    // An overlap bound nothing meets: the health check after the first chunk fails.
    auto sim = make_pile();
    sim.run(300);
    sim.set_health_check(0, 1e-12);
    run::options failing;
    failing.check_health_every_chunk = true;
    failing.checkpoint.failure_file = dir.path / "last_good.checkpoint";
    run::last_good_vtp vtp(dir.path / "last_good.vtp");
    CHECK_THROWS_AS(run::run_to(sim, 1000, failing, vtp), simulation_failure);
    REQUIRE(vtp.written());
    CHECK(vtp.step() == 300);
    CHECK(fs::exists(vtp.file()));
    auto good = make_pile();
    io::load_checkpoint(good, failing.checkpoint.failure_file);
    CHECK(good.step_count() == 300);
}

TEST_CASE("the VTK series and the LAMMPS dump observers write a frame at each of their steps") {
    const scratch_dir dir("files");
    auto sim = make_pile();
    run::vtk_series_observer vtk(dir.path, 400);
    run::lammps_dump_observer dump(dir.path / "pile.dump", 1000, {1}, {0.0, 0.0, -0.01}, {0.1, 0.2, 0.01});
    run::vtk_series_observer no_vtk(dir.path / "none", 0);
    run::run_to(sim, steps, {}, vtk, dump, no_vtk);
    const auto frames = vtk.frames();
    REQUIRE(frames.size() == multiples(400, steps, true).size());
    CHECK(frames.back().time == sim.time());
    for (const auto& f : frames) CHECK(fs::exists(dir.path / f.file));
    CHECK(io::read_pvd(dir.path / "particles.pvd").size() == frames.size());
    CHECK_FALSE(fs::exists(dir.path / "none"));
    std::ifstream in(dir.path / "pile.dump");
    std::vector<std::string> timesteps;
    for (std::string line; std::getline(in, line);)
        if (line == "ITEM: TIMESTEP" && std::getline(in, line)) timesteps.push_back(line);
    CHECK(timesteps == std::vector<std::string>{"0", "1000", "2000", "2500"});
}
