// restitution: simulates one head-on collision with talus's own viscoelastic Hertz law and Gear
// integrator and prints the restitution coefficient, the contact time and the maximum overlap.
// With --target-e E it finds the damping time a that gives restitution E at the given speed.
//
//   restitution [--young-modulus 5e6] [--poisson 0.45] [--damping-time 1.5e-6] [--diameter 0.01]
//               [--density 2500] [--diameter2 0.01] [--density2 2500] [--velocity 1.0]
//               [--wall] [--target-e E]
//
// Output: key=value lines (SI units). Bad input: one line on stderr naming the flag, exit 2.

#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/theory/hertz.hpp>

#include <CLI/CLI.hpp>
#include "../common/command_line.hpp"  // one-line refusals

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace {

using model = talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::viscous_coulomb>;

struct setup {
    double young_modulus = 5e6;
    double poisson = 0.45;
    double damping_time = 1.5e-6;
    double diameter = 0.01;
    double density = 2500.0;
    double diameter2 = 0.01;
    double density2 = 2500.0;
    double velocity = 1.0;
    bool wall = false;
};

/// dt = (elastic Hertz contact time) / steps_per_contact: 2000 puts Gear's error in e near 1e-7.
constexpr double steps_per_contact = 2000.0;

talus::material material_of(const setup& s) {
    return {"particle", s.young_modulus, s.poisson, s.density};
}

/// The head-on contact the simulation will see (sphere masses, the paper's choice).
talus::theory::head_on_contact contact_of(const setup& s) {
    const talus::body_model sphere;
    const double r1 = 0.5 * s.diameter, m1 = sphere.mass(r1, s.density);
    if (s.wall) return talus::theory::wall_contact(material_of(s), r1, m1, material_of(s));
    const double r2 = 0.5 * s.diameter2, m2 = sphere.mass(r2, s.density2);
    talus::material second = material_of(s);
    second.density = s.density2;
    return talus::theory::pair_contact(material_of(s), r1, m1, second, r2, m2);
}

/// Runs the collision in simulation<Boundary>: particle 0 approaches particle 1 (or the floor)
/// with relative normal speed v. Contact starts when the overlap becomes positive and ends when
/// the normal force returns to zero; both instants and the peak overlap are interpolated between
/// steps (linear, linear, parabolic).
template <class Boundary>
talus::theory::collision_outcome simulate(const setup& s, double damping, Boundary boundary) {
    using sim_type = talus::simulation<talus::space2, model, talus::integrate::gear<>, Boundary, talus::drive::none>;
    using vec = Eigen::Vector2d;
    talus::material first = material_of(s), second = material_of(s);
    second.density = s.density2;
    model::pair_parameters params;
    params.normal.damping_time = damping;
    params.tangential.friction = 0.0;  // a head-on collision has no tangential force anyway
    talus::pair_table<model::pair_parameters> table(2, params);
    sim_type sim({first, second}, table, std::move(boundary));
    sim.gravity().setZero();

    const auto contact = contact_of(s);
    const double v = s.velocity;
    const double dt = talus::theory::elastic_contact_time(contact, v) / steps_per_contact;
    const double approach = 20.0 * v * dt;  // 20 free steps before the contact
    const talus::body_model sphere;
    const double r1 = 0.5 * s.diameter;
    const double r2 = 0.5 * s.diameter2;
    if (s.wall) {
        // Floor at y = 0; the particle falls onto it.
        sim.particles().add(vec(0.0, r1 + approach), r1, s.density, 0, sphere, vec(0.0, -v));
    } else {
        const double m1 = sphere.mass(r1, s.density), m2 = sphere.mass(r2, s.density2);
        // Centre of mass at rest, relative speed v.
        sim.particles().add(vec(0.0, 0.0), r1, s.density, 0, sphere, vec(v * m2 / (m1 + m2), 0.0));
        sim.particles().add(vec(r1 + r2 + approach, 0.0), r2, s.density2, 1, sphere, vec(-v * m1 / (m1 + m2), 0.0));
    }
    sim.initialize(dt);

    // Overlap and its rate (> 0 approaching) from the current state.
    const auto& p = sim.particles();
    const auto overlap_and_rate = [&]() -> std::pair<double, double> {
        if (s.wall) return {r1 - p.position[0].y(), -p.velocity[0].y()};
        const vec d = p.position[1] - p.position[0];
        const vec n = d.normalized();
        return {r1 + r2 - d.norm(), (p.velocity[0] - p.velocity[1]).dot(n)};
    };
    // The force is positive exactly while overlap > 0 and overlap + a rate > 0.
    const auto force_sign = [&](double overlap, double rate) { return overlap + damping * rate; };

    auto [overlap, rate] = overlap_and_rate();
    double start = -1.0, end = -1.0;
    double peak[3] = {-1.0, -1.0, -1.0};  // overlaps at the last three steps while touching
    double max_overlap = 0.0;
    const long max_steps = static_cast<long>(100.0 * steps_per_contact);
    for (long n = 0; n < max_steps; ++n) {
        const double t0 = sim.time();
        const double g0 = force_sign(overlap, rate), d0 = overlap;
        sim.step();
        std::tie(overlap, rate) = overlap_and_rate();
        if (!std::isfinite(overlap) || !std::isfinite(rate))
            throw talus::simulation_failure("the collision produced a non-finite state");
        if (start < 0.0 && overlap > 0.0) start = t0 + dt * (-d0) / (overlap - d0);
        if (start < 0.0) continue;
        peak[0] = peak[1], peak[1] = peak[2], peak[2] = overlap;
        if (peak[0] >= 0.0 && peak[1] >= peak[0] && peak[1] >= peak[2]) {
            // Vertex of the parabola through the three samples.
            const double curvature = peak[0] - 2.0 * peak[1] + peak[2];
            const double shift = curvature < 0.0 ? 0.5 * (peak[0] - peak[2]) / curvature : 0.0;
            max_overlap = std::max(max_overlap, peak[1] - 0.25 * (peak[0] - peak[2]) * shift);
        }
        const double g1 = force_sign(overlap, rate);
        // While separating g < overlap, so g reaches zero first; g is smooth across the instant.
        if (end < 0.0 && g0 > 0.0 && g1 <= 0.0) end = t0 + dt * g0 / (g0 - g1);
        if (end >= 0.0 && overlap < 0.0) break;  // separated: the velocities are final
    }
    if (end < 0.0 || overlap >= 0.0) throw talus::simulation_failure("the collision did not end");
    return {-rate / v, end - start, max_overlap};
}

talus::theory::collision_outcome run_collision(const setup& s, double damping) {
    if (s.wall) return simulate(s, damping, talus::boundary::box_walls(-1.0, 1.0, 0.0, 0));
    return simulate(s, damping, talus::boundary::open{});
}

/// The damping that gives restitution `target` in this tool's own simulation: secant iterations
/// on the simulated e(a), started from the reference-integration answer of theory::damping_for_restitution.
double calibrate(const setup& s, double target) {
    double a0 = talus::theory::damping_for_restitution(target, contact_of(s), s.velocity);
    double a1 = 1.001 * a0;
    double f0 = run_collision(s, a0).restitution - target;
    double f1 = run_collision(s, a1).restitution - target;
    for (int it = 0; it < 30 && std::abs(f1) > 1e-10; ++it) {
        if (f1 == f0) break;
        const double a2 = a1 - f1 * (a1 - a0) / (f1 - f0);
        a0 = a1, f0 = f1;
        a1 = a2 > 0.0 ? a2 : 0.5 * a0;
        f1 = run_collision(s, a1).restitution - target;
    }
    if (!(std::abs(f1) < 1e-6)) throw talus::simulation_failure("calibration of the damping did not converge");
    return a1;
}

/// The elastic overlap relative to the smaller radius (Hertz theory needs it well below 1).
double overlap_ratio(const setup& s) {
    const double smallest_radius = 0.5 * (s.wall ? s.diameter : std::min(s.diameter, s.diameter2));
    return talus::theory::elastic_max_overlap(contact_of(s), s.velocity) / smallest_radius;
}

/// The refusal when the elastic overlap would exceed the radius, naming the flag that made it
/// large: of the flags given, the one whose default value lowers the ratio most (--velocity
/// when none does).
std::optional<std::string> overlap_refusal(const setup& s, const CLI::App& app) {
    const double ratio = overlap_ratio(s);
    if (ratio < 1.0) return std::nullopt;
    const setup defaults;
    struct candidate {
        const char* flag;
        double setup::*field;
        const char* unit;
        const char* problem;
    };
    const candidate candidates[] = {
        {"--velocity", &setup::velocity, "m/s", "too fast for this material"},
        {"--young-modulus", &setup::young_modulus, "Pa", "too soft for this impact"},
        {"--density", &setup::density, "kg/m^3", "too heavy for this impact"},
        {"--density2", &setup::density2, "kg/m^3", "too heavy for this impact"},
        {"--diameter", &setup::diameter, "m", "out of proportion to the other diameter"},
        {"--diameter2", &setup::diameter2, "m", "out of proportion to the other diameter"},
    };
    const candidate* blamed = &candidates[0];
    double best = ratio;
    for (const auto& c : candidates) {
        if (app.count(c.flag) == 0 || (s.wall && (c.field == &setup::density2 || c.field == &setup::diameter2)))
            continue;
        setup reset = s;
        reset.*(c.field) = defaults.*(c.field);
        const double r = overlap_ratio(reset);
        if (r < best) best = r, blamed = &c;
    }
    const double smallest_radius = 0.5 * (s.wall ? s.diameter : std::min(s.diameter, s.diameter2));
    char line[256];
    std::snprintf(line, sizeof line, "%s: %g %s is %s: the elastic overlap %g m would exceed the radius %g m",
                  blamed->flag, s.*(blamed->field), blamed->unit, blamed->problem, ratio * smallest_radius,
                  smallest_radius);
    return std::string(line);
}

int fail(const std::string& message) {
    std::fprintf(stderr, "restitution: %s\n", message.c_str());
    return 2;
}

}  // namespace

int main(int argc, char** argv) {
    setup s;
    double target_e = -1.0;
    CLI::App app{
        "Head-on collision with talus's viscoelastic Hertz law (Brilliantov et al. 1996) and the\n"
        "6-value Gear integrator; prints e=, contact_time= [s] and max_overlap= [m] (SI units).\n"
        "Particles are spheres (m = pi d^3 rho / 6). dt = elastic Hertz contact time / 2000.\n"
        "With --target-e, the collision is run with the damping that gives that e, printed as damping=.",
        "restitution"};
    app.add_option("--young-modulus", s.young_modulus, "Young's modulus E [Pa]")->capture_default_str();
    app.add_option("--poisson", s.poisson, "Poisson's ratio nu, in (-1, 0.5)")->capture_default_str();
    app.add_option("--damping-time", s.damping_time, "damping time a [s] of F = k d^1.5 + a k d^0.5 d_dot")
        ->capture_default_str();
    app.add_option("--diameter", s.diameter, "diameter of particle 1 [m]")->capture_default_str();
    app.add_option("--density", s.density, "density of particle 1 [kg/m^3]")->capture_default_str();
    app.add_option("--diameter2", s.diameter2, "diameter of particle 2 [m] (ignored with --wall)")
        ->capture_default_str();
    app.add_option("--density2", s.density2, "density of particle 2 [kg/m^3] (ignored with --wall)")
        ->capture_default_str();
    app.add_option("--velocity", s.velocity, "impact speed, the relative normal velocity [m/s]")->capture_default_str();
    app.add_flag("--wall", s.wall, "collide with a flat wall of the same material (infinite radius and mass)");
    app.add_option("--target-e", target_e,
                   "restitution to calibrate the damping for, in [0.05, 1) (default: none, run at --damping-time)");
    talus_programs::add_version_flag(app, "restitution");
    if (const auto code = talus_programs::parse_or_exit_code(app, argc, argv, "restitution")) return *code;

    const bool calibrating = app.count("--target-e") > 0;
    try {  // the library's checks, the parameter spelled as its flag
        talus::require_positive("--young-modulus", s.young_modulus);
        talus::require_poisson_ratio("--poisson", s.poisson);
        talus::require_non_negative("--damping-time", s.damping_time);
        talus::require_positive("--diameter", s.diameter);
        talus::require_positive("--density", s.density);
        talus::require_positive("--diameter2", s.diameter2);
        talus::require_positive("--density2", s.density2);
        talus::require_positive("--velocity", s.velocity);
        if (calibrating) talus::theory::require_calibratable_restitution("--target-e", target_e);
    } catch (const talus::invalid_parameter& e) {
        return fail(e.what());
    }

    // Hertz theory needs overlaps well below the radius; beyond it the geometry is meaningless.
    if (const auto refusal = overlap_refusal(s, app)) return fail(*refusal);

    try {
        const double damping = calibrating ? calibrate(s, target_e) : s.damping_time;
        const auto r = run_collision(s, damping);
        std::printf("e=%.10g\ncontact_time=%.10g\nmax_overlap=%.10g\n", r.restitution, r.contact_time, r.max_overlap);
        if (calibrating) std::printf("damping=%.10g\n", damping);
    } catch (const talus::invalid_parameter& e) {
        return fail(e.what());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "restitution: %s\n", e.what());
        return 1;
    }
    return 0;
}
