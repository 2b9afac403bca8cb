#pragma once
// Checkpoints of a simulation<>: the complete state, so that a run loaded from one continues
// bit-identically to the run that wrote it (tests/io/test_checkpoint.cpp proves it).
//
// Stored (in an io::archive: format version, checksum, atomic write):
//   the particles (every array, exact bytes); time, step count, dt, start time and the time the
//   contact history was committed; committed pair history keyed by particle pair (i, j) and wall
//   history keyed by (particle, wall), so it survives any neighbour rebuild; the integrator's own
//   state (Gear: its block of scaled derivatives); the driver's state (prescribed_velocity: the
//   reference coordinate and the profile); and the caller's named extra records (random-number
//   state, output offsets, run parameters).
// Checked on load, refused with one line naming the file when they differ: the simulation type
// (contact model, integrator, boundary, driver, dimension), materials, pair parameters, boundary
// geometry and gravity. The file itself is refused when it is foreign, truncated or corrupt.
//
// Why resuming is bit-identical although the resumed run rebuilds its neighbour list at other
// moments: contacts are kept sorted by (i, j), candidates that do not touch contribute nothing,
// so every particle sums the same touching pairs in the same order whatever the list's build time.

#include <talus/boundary/box.hpp>
#include <talus/core/error.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/io/archive.hpp>
#include <talus/io/checkpoint_extra.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace talus::io {

inline constexpr std::string_view checkpoint_kind = "talus simulation checkpoint";
inline constexpr std::uint32_t checkpoint_version = 1;

namespace detail {

/// The compiler's spelling of a type (GCC and Clang), to refuse a checkpoint of another model.
template <class T>
std::string type_name() {
    const std::string_view f = __PRETTY_FUNCTION__;
    const auto begin = f.find("T = ") + 4;
    auto end = f.find_first_of(";]", begin);
    return std::string(f.substr(begin, end - begin));
}

/// Values made of doubles (contact history, drive profiles, pair parameters: plain structs of
/// doubles and fixed-size Eigen vectors) as flat doubles, byte for byte.
template <class T>
void append_doubles(std::vector<double>& out, const T& value) {
    static_assert(std::is_standard_layout_v<T> && sizeof(T) % sizeof(double) == 0,
                  "checkpoint: this value must be a plain struct of doubles");
    const std::size_t at = out.size();
    out.resize(at + sizeof(T) / sizeof(double));
    std::memcpy(out.data() + at, static_cast<const void*>(&value), sizeof(T));
}
template <class T>
T doubles_to(const double* data) {
    T value{};
    std::memcpy(static_cast<void*>(&value), data, sizeof(T));
    return value;
}
template <class T>
constexpr std::size_t double_count() {
    return sizeof(T) / sizeof(double);
}

}  // namespace detail

/// An integrator whose state between steps goes into a checkpoint: it carries
/// `i.save_checkpoint(writer)` and `i.load_checkpoint(reader, dof_count)` (called after
/// simulation::initialize, which primes it; `load_checkpoint` then overwrites its state).
/// Models: gear<>, odeint_rk4, verlet_implicit_friction; not odeint_velocity_verlet, which keeps
/// its last acceleration inside Boost's stepper.
template <class Integrator>
concept checkpointable_integrator =
    requires(const Integrator& ci, Integrator& i, archive_writer& w, const archive_reader& r, std::size_t dof_count) {
        ci.save_checkpoint(w);
        i.load_checkpoint(r, dof_count);
    };

/// How a driver's state goes into a checkpoint (specialize for your own driver).
/// `none` has none; `fixed` re-binds to the saved positions, which hold its values exactly.
template <class Driver>
struct checkpoint_driver {
    static constexpr bool supported = std::is_same_v<Driver, drive::none> || std::is_same_v<Driver, drive::fixed>;
    static void save(archive_writer&, const Driver&) {}
    static void load(const archive_reader&, Driver&) {}
};

/// prescribed_velocity: which degree of freedom, the reference coordinate and the profile.
template <class Profile>
struct checkpoint_driver<drive::prescribed_velocity<Profile>> {
    static constexpr bool supported = true;
    using driver = drive::prescribed_velocity<Profile>;
    static void save(archive_writer& w, const driver& d) {
        const auto c = d.constraint(0);
        w.put("driver.particle", static_cast<std::uint64_t>(c.particle));
        w.put("driver.dof", static_cast<std::int32_t>(c.dof));
        w.put("driver.reference", d.reference());
        std::vector<double> profile;
        detail::append_doubles(profile, d.profile());
        w.put("driver.profile", profile);
    }
    static void load(const archive_reader& r, driver& d) {
        const auto c = d.constraint(0);
        if (r.get<std::uint64_t>("driver.particle") != c.particle || r.get<std::int32_t>("driver.dof") != c.dof)
            throw invalid_parameter("driver", "the checkpoint drives another particle or degree of freedom");
        d.profile() =
            detail::doubles_to<Profile>(r.get_vector<double>("driver.profile", detail::double_count<Profile>()).data());
        d.set_reference(r.get<double>("driver.reference"));
    }
};

/// A simulation that save_checkpoint and load_checkpoint accept: its integrator is a
/// checkpointable_integrator and its driver has checkpoint support (io::checkpoint_driver).
template <class Simulation>
concept checkpointable_simulation = checkpointable_integrator<typename Simulation::integrator_type> &&
                                    checkpoint_driver<typename Simulation::driver_type>::supported;

namespace detail {

/// The configuration a checkpoint must match: types, materials, pair parameters, walls, gravity.
template <class Sim>
struct checkpoint_configuration {
    std::string type;
    std::vector<double> materials;  ///< E, nu, rho per material
    std::vector<double> interactions;
    std::vector<double> boundary;
    std::vector<double> gravity;

    static checkpoint_configuration of(const Sim& sim) {
        checkpoint_configuration c;
        c.type = "dim " + std::to_string(Sim::space_type::dim) + "; contact " +
                 type_name<typename Sim::contact_type>() + "; integrator " +
                 type_name<typename Sim::integrator_type>() + "; boundary " + type_name<typename Sim::boundary_type>() +
                 "; driver " + type_name<typename Sim::driver_type>();
        for (const auto& m : sim.materials())
            c.materials.insert(c.materials.end(), {m.young_modulus, m.poisson_ratio, m.density});
        const auto& table = sim.interactions();
        for (std::size_t a = 0; a < table.size(); ++a)
            for (std::size_t b = a; b < table.size(); ++b) append_doubles(c.interactions, table(a, b));
        const auto& box = sim.boundary();
        if constexpr (requires {
                          box.lower(0);
                          box.upper(0);
                          box.face_of(0, 0);
                      }) {
            for (int a = 0; a < 3; ++a) {
                c.boundary.insert(c.boundary.end(), {box.lower(a), box.upper(a)});
                for (int side = 0; side < 2; ++side) c.boundary.push_back(box.face_of(a, side) == boundary::face::wall);
                c.boundary.push_back(box.periodicity().periodic[a]);
            }
        }
        c.boundary.push_back(box.wall_material());
        c.gravity.assign(sim.gravity().data(), sim.gravity().data() + Sim::space_type::dim);
        return c;
    }
    void save(archive_writer& w) const {
        w.put("config.type", type);
        w.put("config.materials", materials);
        w.put("config.interactions", interactions);
        w.put("config.boundary", boundary);
        w.put("config.gravity", gravity);
    }
    /// Throws invalid_parameter(file, what differs) when the stored configuration is not this one.
    void require_same(const archive_reader& r, const std::filesystem::path& path) const {
        const auto refuse = [&](const std::string& what) {
            throw invalid_parameter(path.string(), "checkpoint of a different " + what);
        };
        const std::string stored = r.get_string("config.type");
        if (stored != type) refuse("simulation type (saved: " + stored + "; this program: " + type + ")");
        const auto bits_equal = [](const std::vector<double>& a, const std::vector<double>& b) {
            return a.size() == b.size() &&
                   (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
        };
        if (!bits_equal(r.get_vector<double>("config.materials"), materials))
            refuse("set of materials (E, nu, density)");
        if (!bits_equal(r.get_vector<double>("config.interactions"), interactions)) refuse("set of contact parameters");
        if (!bits_equal(r.get_vector<double>("config.boundary"), boundary)) refuse("container geometry");
        if (!bits_equal(r.get_vector<double>("config.gravity"), gravity)) refuse("gravity");
    }
};

}  // namespace detail

/// Writes the complete state of `sim` (initialized, between steps) and `extra` to `path`
/// atomically (temporary file, fsync, rename). Throws std::runtime_error("<path>: ...") on I/O
/// failure. A simulation whose integrator or driver has no checkpoint support does not compile.
template <checkpointable_simulation Sim>
void save_checkpoint(const Sim& sim, const std::filesystem::path& path, const checkpoint_extra& extra = {}) {
    if (!(sim.dt() > 0.0)) throw invalid_parameter("checkpoint", "the simulation is not initialized");
    archive_writer w(std::string(checkpoint_kind), checkpoint_version);
    detail::checkpoint_configuration<Sim>::of(sim).save(w);
    put_particles(w, "particles", sim.particles());
    const auto state = sim.export_run_state();
    w.put("run.dt", state.dt);
    w.put("run.start_time", state.start_time);
    w.put("run.history_time", state.history_time);
    w.put("run.steps", state.steps);
    w.put("run.time", sim.time());  // for readers; recomputed from start_time + steps * dt on load
    std::vector<double> pair_history, wall_history;
    if constexpr (Sim::has_history) {
        for (const auto& h : state.pair_history) detail::append_doubles(pair_history, h);
        for (const auto& h : state.wall_history) detail::append_doubles(wall_history, h);
    }
    w.put("history.pair_first", state.pair_first);
    w.put("history.pair_second", state.pair_second);
    w.put("history.pair_values", pair_history);
    w.put("history.wall_slot", state.wall_slot);
    w.put("history.wall_values", wall_history);
    sim.integrator().save_checkpoint(w);
    checkpoint_driver<typename Sim::driver_type>::save(w, sim.driver());
    extra.write_to(w);
    w.write(path);
}

/// The extra records of a checkpoint, without loading its state: what a program needs to know of
/// the run before it can build the simulation to load it into. Same refusals as load_checkpoint
/// for a foreign, truncated or corrupt file.
inline checkpoint_extra read_checkpoint_extra(const std::filesystem::path& path) {
    const archive_reader r(path, std::string(checkpoint_kind), checkpoint_version);
    try {
        return checkpoint_extra::read_from(r);
    } catch (const invalid_parameter& e) {
        if (e.parameter() == path.string()) throw;
        throw invalid_parameter(path.string(), e.what());
    }
}

/// Loads a checkpoint written by save_checkpoint into `sim`, which must be constructed with the
/// same configuration (materials, pair parameters, boundary, gravity, driver target); the
/// particles, time, history, integrator and driver state are replaced, and the run continues with
/// step() as the saved one would have. Returns the extra records. A foreign, truncated, corrupt or
/// mismatching file throws talus::invalid_parameter (one line naming the file) and leaves `sim`
/// untouched.
template <checkpointable_simulation Sim>
checkpoint_extra load_checkpoint(Sim& sim, const std::filesystem::path& path) {
    using Space = typename Sim::space_type;
    using H = typename Sim::history_type;
    const archive_reader r(path, std::string(checkpoint_kind), checkpoint_version);
    const auto in_file = [&](auto&& read) {  // record-level problems name the file too
        try {
            return read();
        } catch (const invalid_parameter& e) {
            if (e.parameter() == path.string()) throw;
            throw invalid_parameter(path.string(), e.what());
        }
    };
    detail::checkpoint_configuration<Sim>::of(sim).require_same(r, path);
    // Read everything before touching `sim`.
    auto particles = in_file([&] { return get_particles<Space>(r, "particles"); });
    typename Sim::run_state state;
    checkpoint_extra extra;
    in_file([&] {
        state.dt = r.get<double>("run.dt");
        state.start_time = r.get<double>("run.start_time");
        state.history_time = r.get<double>("run.history_time");
        state.steps = r.get<std::uint64_t>("run.steps");
        state.pair_first = r.get_vector<std::uint32_t>("history.pair_first");
        state.pair_second = r.get_vector<std::uint32_t>("history.pair_second", state.pair_first.size());
        state.wall_slot = r.get_vector<std::uint64_t>("history.wall_slot");
        if constexpr (Sim::has_history) {
            constexpr std::size_t words = detail::double_count<H>();
            const auto pairs = r.get_vector<double>("history.pair_values", state.pair_first.size() * words);
            const auto walls = r.get_vector<double>("history.wall_values", state.wall_slot.size() * words);
            for (std::size_t k = 0; k < state.pair_first.size(); ++k)
                state.pair_history.push_back(detail::doubles_to<H>(&pairs[k * words]));
            for (std::size_t k = 0; k < state.wall_slot.size(); ++k)
                state.wall_history.push_back(detail::doubles_to<H>(&walls[k * words]));
        } else if (!state.pair_first.empty() || !state.wall_slot.empty()) {
            throw invalid_parameter("history", "contact history stored for a memoryless contact law");
        }
        extra = checkpoint_extra::read_from(r);
        return 0;
    });
    if (!(state.dt > 0.0) || !std::isfinite(state.start_time))
        throw invalid_parameter(path.string(), "invalid time step or start time");
    // A scratch copy takes the state first, so a late failure leaves `sim` as it was.
    Sim restored = sim;
    in_file([&] {
        restored.particles() = particles;
        restored.initialize(state.dt, state.start_time);  // validates, binds the driver, primes the integrator
        restored.integrator().load_checkpoint(r, particles.size() * Space::dof);
        checkpoint_driver<typename Sim::driver_type>::load(r, restored.driver());
        restored.particles() = std::move(particles);  // initialize() imposed the driver and evaluated forces
        restored.import_run_state(state);
        return 0;
    });
    sim = std::move(restored);
    return extra;
}

}  // namespace talus::io
