// io/checkpoint.hpp: N steps, checkpoint, load into a fresh simulation, M steps equals N + M
// uninterrupted steps bit for bit (Gear and RK4; memoryless and history-carrying contact laws;
// a driver; walls and a periodic seam; 1 and 2 threads), and refusal of bad files.
#include "scratch.hpp"
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

using namespace talus;
namespace fs = std::filesystem;

namespace {

/// This file's scratch directories, under TALUS_BINARY_DIR/test_checkpoint_scratch.
struct scratch_dir : talus_test::scratch_dir {
    explicit scratch_dir(const std::string& name) : talus_test::scratch_dir("test_checkpoint_scratch", name) {}
};
using talus_test::slurp;
using talus_test::spit;

using hertz_coulomb = contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>;
using linear_strack = contact::model<contact::linear_spring_dashpot, contact::cundall_strack>;

template <class Contact>
typename Contact::pair_parameters parameters() {
    if constexpr (std::is_same_v<Contact, hertz_coulomb>) return {{1.5e-6}, {1.0, 0.3}};
    else return {{2e4, 0.7}, {1e4, 0.5, 0.4}};
}

template <class Contact, class Integrator, class Boundary>
using driven_sim = simulation<space2, Contact, Integrator, Boundary, drive::oscillating>;

/// A staggered polydisperse pile with random velocities and spins, and a 6:1 intruder driven
/// along x (particle 0). Everything but the particles is what a resuming program rebuilds.
template <class Sim>
Sim make_sim() {
    const std::vector<material> mats{{"bed", 5e6, 0.45, 2500}, {"intruder", 5e6, 0.45, 1000}};
    pair_table<typename Sim::pair_parameters> table(2, parameters<typename Sim::contact_type>());
    typename Sim::boundary_type box(0.0, 0.16, 0.0, 0);
    return Sim(mats, table, box,
               drive::oscillating(0, 0, drive::sinusoid{0.3, 40.0, 0.0}));  // particle 0: the intruder
}
template <class Sim>
void fill(Sim& sim, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const body_model sphere;
    const double d = 0.01, intruder_r = 0.03;
    const Eigen::Vector2d centre(0.08, 0.06);
    auto& p = sim.particles();
    p.add(centre, intruder_r, 1000, 1, sphere);
    for (int row = 0; row < 11; ++row)
        for (int col = 0; col < 15; ++col) {
            const Eigen::Vector2d x((col + 0.5 + 0.5 * (row % 2)) * 0.95 * d, (0.5 + 0.82 * row) * d);
            if ((x - centre).norm() < intruder_r + 0.5 * d) continue;
            const std::size_t i = p.add(x, 0.5 * d * (0.9 + 0.1 * u(rng)), 2500, 0, sphere,
                                        Eigen::Vector2d(0.2 * (u(rng) - 0.5), 0.2 * (u(rng) - 0.5)));
            p.angular_velocity[i] = 20.0 * (u(rng) - 0.5);
        }
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

/// Every stored bit of two simulations: particles, time, step, integrator, history.
template <class Sim>
void require_identical(const Sim& a, const Sim& b) {
    const auto& p = a.particles();
    const auto& q = b.particles();
    CHECK(same_bits(p.position, q.position));
    CHECK(same_bits(p.velocity, q.velocity));
    CHECK(same_bits(p.angle, q.angle));
    CHECK(same_bits(p.angular_velocity, q.angular_velocity));
    CHECK(same_bits(p.force, q.force));
    CHECK(same_bits(p.torque, q.torque));
    CHECK(same_bits(p.id, q.id));
    CHECK(a.step_count() == b.step_count());
    const double ta = a.time(), tb = b.time();
    CHECK(std::memcmp(&ta, &tb, sizeof(double)) == 0);
    if constexpr (requires { a.integrator().state(); })
        CHECK(same_bits(a.integrator().state(), b.integrator().state()));
    const auto sa = a.export_run_state(), sb = b.export_run_state();
    CHECK(same_bits(sa.pair_first, sb.pair_first));
    CHECK(same_bits(sa.pair_second, sb.pair_second));
    CHECK(same_bits(sa.wall_slot, sb.wall_slot));
    CHECK(sa.pair_history.size() == sb.pair_history.size());
    if (sa.pair_history.size() == sb.pair_history.size() && !sa.pair_history.empty())
        CHECK(std::memcmp(sa.pair_history.data(), sb.pair_history.data(),
                          sa.pair_history.size() * sizeof(sa.pair_history[0])) == 0);
    CHECK(std::memcmp(&sa.history_time, &sb.history_time, sizeof(double)) == 0);
}

template <class Contact, class Integrator, class Boundary>
void check_resume_is_bit_identical(int threads_before, int threads_after, const std::string& name) {
    using Sim = driven_sim<Contact, Integrator, Boundary>;
    const double dt = 2e-6;
    const std::uint64_t n_steps = 1500, m_steps = 1500;
    scratch_dir dir("resume_" + name);
    const fs::path file = dir.path / "run.checkpoint";

    Sim uninterrupted = make_sim<Sim>();
    fill(uninterrupted, 5);
    uninterrupted.set_threads(threads_before);
    uninterrupted.initialize(dt);
    uninterrupted.run(n_steps);
    io::checkpoint_extra extra;
    extra.put("seed", std::uint64_t{5});
    extra.put("label", std::string("first leg"));
    io::save_checkpoint(uninterrupted, file, extra);
    const std::size_t builds_first_leg = uninterrupted.neighbors().build_count();
    const auto touching_at_checkpoint = uninterrupted.touching_pairs();
    const auto history_at_checkpoint = uninterrupted.export_run_state();
    uninterrupted.run(m_steps);

    Sim resumed = make_sim<Sim>();
    resumed.set_threads(threads_after);
    const auto extra_back = io::load_checkpoint(resumed, file);
    CHECK(extra_back.template get<std::uint64_t>("seed") == 5);
    CHECK(extra_back.get_string("label") == "first leg");
    CHECK(resumed.step_count() == n_steps);
    resumed.run(m_steps);

    MESSAGE(name << ": " << uninterrupted.particles().size() << " particles, " << touching_at_checkpoint
                 << " touching pairs and " << history_at_checkpoint.pair_history.size() << " pair + "
                 << history_at_checkpoint.wall_history.size() << " wall histories at the checkpoint; neighbour builds "
                 << builds_first_leg << " then " << uninterrupted.neighbors().build_count() - builds_first_leg
                 << " (uninterrupted), " << resumed.neighbors().build_count() << " (resumed)");
    // The run must be non-trivial: contacts, rebuilds in both legs, history where the law has it.
    CHECK(touching_at_checkpoint > 40);
    CHECK(builds_first_leg >= 2);
    CHECK(uninterrupted.neighbors().build_count() - builds_first_leg >= 2);
    if constexpr (Contact::has_history) {
        CHECK(history_at_checkpoint.pair_history.size() > 40);
        CHECK(history_at_checkpoint.wall_history.size() >= 5);
    }
    require_identical(uninterrupted, resumed);
}

}  // namespace

TEST_CASE("checkpoint: gear, Hertz + viscous Coulomb, box walls, driver: resumed run is bit-identical") {
    check_resume_is_bit_identical<hertz_coulomb, integrate::gear<>, boundary::box_walls>(1, 1, "gear_hertz_walls");
}
TEST_CASE("checkpoint: gear, linear + Cundall-Strack (history), box walls: resumed run is bit-identical") {
    check_resume_is_bit_identical<linear_strack, integrate::gear<>, boundary::box_walls>(1, 1, "gear_strack_walls");
}
TEST_CASE("checkpoint: gear, linear + Cundall-Strack, periodic x: bit-identical, saved on 1 thread, resumed on 2") {
    check_resume_is_bit_identical<linear_strack, integrate::gear<>, boundary::periodic_x>(1, 2,
                                                                                          "gear_strack_periodic_1_2");
}
TEST_CASE("checkpoint: gear, Hertz + viscous Coulomb, periodic x: bit-identical, saved on 2 threads, resumed on 1") {
    check_resume_is_bit_identical<hertz_coulomb, integrate::gear<>, boundary::periodic_x>(2, 1,
                                                                                          "gear_hertz_periodic_2_1");
}
TEST_CASE(
    "checkpoint: odeint_rk4, linear + Cundall-Strack, box walls: bit-identical, saved on 1 thread, resumed on 2") {
    check_resume_is_bit_identical<linear_strack, integrate::odeint_rk4, boundary::box_walls>(1, 2,
                                                                                             "rk4_strack_walls_1_2");
}

TEST_CASE(
    "checkpoint: verlet_implicit_friction, Hertz + viscous Coulomb, box walls: bit-identical, saved on 1 thread, resumed on 2") {
    check_resume_is_bit_identical<hertz_coulomb, integrate::verlet_implicit_friction, boundary::box_walls>(
        1, 2, "vif_hertz_walls_1_2");
}
TEST_CASE(
    "checkpoint: verlet_implicit_friction, Hertz + viscous Coulomb, periodic x: bit-identical, saved on 2 threads, resumed on 1") {
    check_resume_is_bit_identical<hertz_coulomb, integrate::verlet_implicit_friction, boundary::periodic_x>(
        2, 1, "vif_hertz_periodic_2_1");
}

TEST_CASE(
    "checkpoint: Gear's corrected block (before the first step) and its held prediction (after) both resume bit-identically") {
    using Sim = driven_sim<hertz_coulomb, integrate::gear<>, boundary::box_walls>;
    scratch_dir dir("gear_blocks");
    Sim a = make_sim<Sim>();
    fill(a, 5);
    a.initialize(2e-6);
    REQUIRE_FALSE(a.integrator().holds_prediction());
    io::save_checkpoint(a, dir.path / "corrected");
    a.run(700);
    REQUIRE(a.integrator().holds_prediction());
    io::save_checkpoint(a, dir.path / "predicted");
    a.run(700);
    // Each file holds the block the integrator held; checkpoints of sweeps in flight hold the first.
    const auto holds = [&](const char* file, const char* record) {
        return io::archive_reader(dir.path / file, std::string(io::checkpoint_kind), io::checkpoint_version)
            .contains(record);
    };
    CHECK(holds("corrected", "integrator.gear_state"));
    CHECK_FALSE(holds("corrected", "integrator.gear_prediction"));
    CHECK(holds("predicted", "integrator.gear_prediction"));
    Sim from_corrected = make_sim<Sim>(), from_predicted = make_sim<Sim>();
    io::load_checkpoint(from_corrected, dir.path / "corrected");
    io::load_checkpoint(from_predicted, dir.path / "predicted");
    from_corrected.run(1400);
    from_predicted.run(700);
    require_identical(a, from_corrected);
    require_identical(a, from_predicted);
}

TEST_CASE("checkpoint: the test can fail: resuming without the contact history gives another run") {
    using Sim = driven_sim<linear_strack, integrate::gear<>, boundary::box_walls>;
    scratch_dir dir("history_matters");
    Sim a = make_sim<Sim>();
    fill(a, 5);
    a.initialize(2e-6);
    a.run(1500);
    io::save_checkpoint(a, dir.path / "c");
    Sim b = make_sim<Sim>();
    io::load_checkpoint(b, dir.path / "c");
    auto state = b.export_run_state();
    REQUIRE(!state.pair_history.empty());
    state.pair_first.clear(), state.pair_second.clear(), state.pair_history.clear();
    b.import_run_state(state);
    a.run(300);
    b.run(300);
    CHECK_FALSE(same_bits(a.particles().velocity, b.particles().velocity));
}

// Checkpoint support is a compile-time fact of the integrator (tests/compile_fail/bad_checkpoint.cpp:
// save_checkpoint of velocity Verlet does not compile).
static_assert(io::checkpointable_integrator<integrate::gear<>> &&
              io::checkpointable_integrator<integrate::odeint_rk4> &&
              io::checkpointable_integrator<integrate::verlet_implicit_friction>);
static_assert(!io::checkpointable_integrator<integrate::odeint_velocity_verlet>);
static_assert(io::checkpointable_simulation<driven_sim<hertz_coulomb, integrate::gear<>, boundary::box_walls>>);
static_assert(
    !io::checkpointable_simulation<driven_sim<hertz_coulomb, integrate::odeint_velocity_verlet, boundary::box_walls>>);

TEST_CASE("checkpoint: corrupt, truncated, foreign and mismatching files are refused, the simulation is untouched") {
    using Sim = driven_sim<hertz_coulomb, integrate::gear<>, boundary::box_walls>;
    scratch_dir dir("refusals");
    Sim sim = make_sim<Sim>();
    fill(sim, 2);
    sim.initialize(2e-6);
    sim.run(50);
    const fs::path good = dir.path / "good.checkpoint";
    io::save_checkpoint(sim, good);
    CHECK(dir.entry_count() == 1);  // no temporary left behind
    const std::string bytes = slurp(good);

    Sim target = make_sim<Sim>();
    fill(target, 3);
    target.initialize(2e-6);
    const auto before = target.particles().position;
    const auto refused = [&](const fs::path& file, const std::string& expected) {
        CAPTURE(file);
        try {
            io::load_checkpoint(target, file);
            FAIL("accepted " << file);
        } catch (const invalid_parameter& e) {
            const std::string message = e.what();
            CAPTURE(message);
            CHECK(message.find('\n') == std::string::npos);
            CHECK(message.find(file.string()) == 0);
            CHECK(message.find(expected) != std::string::npos);
        }
        CHECK(same_bits(target.particles().position, before));
        CHECK(target.step_count() == 0);
    };
    std::string flipped = bytes;
    flipped[flipped.size() / 2] ^= 0x10;
    spit(dir.path / "corrupt", flipped);
    refused(dir.path / "corrupt", "checksum mismatch");
    spit(dir.path / "truncated", bytes.substr(0, bytes.size() - 100));
    refused(dir.path / "truncated", "truncated");
    spit(dir.path / "foreign", "ITEM: TIMESTEP\n0\n");
    refused(dir.path / "foreign", "not a talus");
    spit(dir.path / "empty", "");
    refused(dir.path / "empty", "empty file");
    refused(dir.path / "missing", "cannot open");
    io::archive_writer other("talus bed", 1);
    other.put("x", 1.0);
    other.write(dir.path / "other_kind");
    refused(dir.path / "other_kind", "expected a 'talus simulation checkpoint'");

    // Same file, other configurations.
    Sim stiffer = make_sim<Sim>();
    stiffer.materials()[0].young_modulus = 6e6;
    CHECK_THROWS_WITH_AS(io::load_checkpoint(stiffer, good), doctest::Contains("different set of materials"),
                         invalid_parameter);
    Sim wider = make_sim<Sim>();
    wider.boundary() = boundary::box_walls(0.0, 0.2, 0.0, 0);
    CHECK_THROWS_WITH_AS(io::load_checkpoint(wider, good), doctest::Contains("different container geometry"),
                         invalid_parameter);
    Sim damped = make_sim<Sim>();
    damped.interactions().set(0, 1, {{2e-6}, {1.0, 0.3}});
    CHECK_THROWS_WITH_AS(io::load_checkpoint(damped, good), doctest::Contains("different set of contact parameters"),
                         invalid_parameter);
    Sim heavier = make_sim<Sim>();
    heavier.gravity()[1] = -10.0;
    CHECK_THROWS_WITH_AS(io::load_checkpoint(heavier, good), doctest::Contains("different gravity"), invalid_parameter);
    using other_model = driven_sim<linear_strack, integrate::gear<>, boundary::box_walls>;
    other_model linear = make_sim<other_model>();
    CHECK_THROWS_WITH_AS(io::load_checkpoint(linear, good), doctest::Contains("different simulation type"),
                         invalid_parameter);
    // And the good file loads.
    io::load_checkpoint(target, good);
    CHECK(target.step_count() == 50);
    CHECK(same_bits(target.particles().position, sim.particles().position));
}

TEST_CASE("checkpoint: a failed write leaves the old checkpoint intact") {
    using Sim = driven_sim<hertz_coulomb, integrate::gear<>, boundary::box_walls>;
    scratch_dir dir("atomic");
    Sim sim = make_sim<Sim>();
    fill(sim, 4);
    sim.initialize(2e-6);
    const fs::path file = dir.path / "c";
    io::save_checkpoint(sim, file);
    const std::string first = slurp(file);
    sim.run(10);
    CHECK_THROWS(io::save_checkpoint(sim, dir.path / "no_such_dir" / "c"));
    fs::permissions(dir.path, fs::perms::owner_read | fs::perms::owner_exec);
    const bool writable = [&] {  // root ignores permissions
        std::ofstream probe(dir.path / "probe");
        return bool(probe);
    }();
    if (!writable) {
        CHECK_THROWS(io::save_checkpoint(sim, file));
        CHECK(slurp(file) == first);
    }
    fs::permissions(dir.path, fs::perms::owner_all);
    fs::remove(dir.path / "probe");
    CHECK(dir.entry_count() == 1);
    io::save_checkpoint(sim, file);  // replaces it
    CHECK(slurp(file) != first);
}
