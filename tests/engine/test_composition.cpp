// Composition: one system, many policy combinations (one TEST_CASE_TEMPLATE), and
// compile-time checks of which types model which concept (mp-units style).
#include "talus_include.hpp"

#include <doctest/doctest.h>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include <cmath>
#include <string>
#include <type_traits>

using namespace talus;

// ---------------------------------------------------------------------------------------------
// Concept satisfaction, and non-satisfaction.
namespace {
/// A normal law that forgot elastic_energy.
struct normal_without_energy {
    struct parameters {};
    struct pair_cache {};
    static pair_cache make_cache(const contact::pair_info&, const parameters&) { return {}; }
    static double force(const pair_cache&, double, double) { return 0.0; }
};
/// A tangential law whose force returns a scalar.
struct scalar_tangential {
    struct parameters {};
    struct pair_cache {};
    template <class V>
    using history = contact::no_history;
    static constexpr bool has_history = false;
    static pair_cache make_cache(const contact::pair_info&, const parameters&) { return {}; }
    static double force(const pair_cache&, double, const Eigen::Vector2d&, const Eigen::Vector2d&,
                        const contact::no_history&, double, contact::no_history&) {
        return 0.0;
    }
};
/// An integrator without name().
struct unnamed_integrator {
    template <class S>
    void initialize(S&, double, double) {}
    template <class S>
    void step(S&, double, double) {}
};
/// A boundary whose periodicity() returns the wrong type.
struct boundary_wrong_periodicity {
    std::size_t wall_count() const { return 0; }
    template <class V, class F>
    void for_each_wall_contact(const V&, double, F&&) const {}
    bool periodicity() const { return false; }
    std::uint16_t wall_material() const { return 0; }
};
}  // namespace

using hertz = contact::hertz_viscoelastic;
using linear = contact::linear_spring_dashpot;
using viscous = contact::viscous_coulomb;
using spring = contact::cundall_strack;

static_assert(contact::normal_law<hertz>);
static_assert(contact::normal_law<linear>);
static_assert(!contact::normal_law<viscous>);
static_assert(!contact::normal_law<normal_without_energy>);
static_assert(!contact::normal_law<int>);

static_assert(contact::tangential_law<viscous>);
static_assert(contact::tangential_law<spring>);
static_assert(!contact::tangential_law<hertz>);
static_assert(!contact::tangential_law<scalar_tangential>);

static_assert(contact::contact_model<contact::model<hertz, viscous>>);
static_assert(contact::contact_model<contact::model<hertz, spring>>);
static_assert(contact::contact_model<contact::model<linear, viscous>>);
static_assert(contact::contact_model<contact::model<linear, spring>>);
static_assert(!contact::contact_model<hertz>);
static_assert(!contact::contact_model<viscous>);
static_assert(!contact::contact_model<int>);

static_assert(integrate::integrator<integrate::gear<>>);
static_assert(integrate::integrator<integrate::gear<integrate::gear_position_only>>);
static_assert(integrate::integrator<integrate::odeint_rk4>);
static_assert(integrate::integrator<integrate::odeint_velocity_verlet>);
static_assert(!integrate::integrator<unnamed_integrator>);
static_assert(!integrate::integrator<boost::numeric::odeint::runge_kutta4<std::vector<double>>>);  // needs the adaptor
static_assert(!integrate::integrator<hertz>);
static_assert(!integrate::integrator<int>);

static_assert(boundary::boundary<boundary::box_walls>);
static_assert(boundary::boundary<boundary::periodic_x>);
static_assert(boundary::boundary<boundary::open>);
static_assert(boundary::boundary<boundary::box>);
static_assert(!boundary::boundary<boundary_wrong_periodicity>);
static_assert(!boundary::boundary<neighbor::verlet_list>);
static_assert(!boundary::boundary<int>);

static_assert(drive::driver<drive::none>);
static_assert(drive::driver<drive::fixed>);
static_assert(drive::driver<drive::oscillating>);
static_assert(drive::driver<drive::prescribed_velocity<drive::constant_velocity>>);
static_assert(!drive::driver<drive::sinusoid>);  // a velocity profile, not a driver
static_assert(!drive::driver<boundary::box_walls>);
static_assert(!drive::driver<int>);
static_assert(drive::velocity_profile<drive::sinusoid>);
static_assert(drive::velocity_profile<drive::constant_velocity>);
static_assert(!drive::velocity_profile<drive::none>);

static_assert(neighbor::neighbor_search<neighbor::verlet_list>);
static_assert(neighbor::neighbor_search<neighbor::brute_force>);
static_assert(!neighbor::neighbor_search<boundary::box_walls>);
static_assert(!neighbor::neighbor_search<int>);

// ---------------------------------------------------------------------------------------------
// One system for every combination, with an exact answer for each part:
// - two columns of two discs dropped onto the floor, exactly aligned: they bounce and come to
//   rest stacked, at heights set by the normal law (floor carries both weights, the pair one);
// - one disc launched sliding without spin along the floor: friction makes it roll, and since
//   every tangential force acts at the contact point, angular momentum about that point gives
//   v = v0 / (1 + I / (m a^2)) (a the contact arm), whatever the tangential law. In the periodic
//   variant it rolls across the seam.
namespace {

const material glass{"glass", 5e6, 0.45, 2500};
constexpr double width = 0.14;

template <class Normal, class Tangential, class Integrator, class Boundary, class Neighbor = neighbor::verlet_list>
struct combination {
    using model = contact::model<Normal, Tangential>;
    using sim = simulation<space2, model, Integrator, Boundary, drive::none, Neighbor>;
    static constexpr bool periodic = std::is_same_v<Boundary, boundary::periodic_x>;

    static typename model::pair_parameters parameters() {
        typename model::pair_parameters p{};
        if constexpr (std::is_same_v<Normal, hertz>) p.normal = {3e-4};  // strongly damped: rests quickly
        if constexpr (std::is_same_v<Normal, linear>) p.normal = {1e4, 0.3};
        if constexpr (std::is_same_v<Tangential, viscous>) p.tangential = {1.0, 0.3};
        if constexpr (std::is_same_v<Tangential, spring>) p.tangential = {1e4, 0.5, 0.3};
        return p;
    }
    static Boundary make_boundary() {
        if constexpr (periodic) {
            return boundary::periodic_x(0.0, width, 0.0);
        } else {
            return boundary::box_walls(0.0, width, 0.0);
        }
    }
    /// Overlap under a load `force` of a contact with effective radius `r_eff`.
    static double overlap_under(double force, double r_eff) {
        const auto cache = model::make_cache({glass, glass, r_eff, 1.0}, parameters());
        if constexpr (std::is_same_v<Normal, hertz>) {
            return std::pow(force / cache.normal.stiffness, 2.0 / 3.0);
        } else {
            return force / cache.normal.stiffness;
        }
    }
};

using hertz_viscous_gear = combination<hertz, viscous, integrate::gear<>, boundary::box_walls>;
using linear_spring_gear = combination<linear, spring, integrate::gear<>, boundary::box_walls>;
using hertz_viscous_rk4 = combination<hertz, viscous, integrate::odeint_rk4, boundary::box_walls>;
using hertz_spring_verlet = combination<hertz, spring, integrate::odeint_velocity_verlet, boundary::box_walls>;
using hertz_viscous_gear_periodic = combination<hertz, viscous, integrate::gear<>, boundary::periodic_x>;
using linear_viscous_gear_brute = combination<linear, viscous, integrate::gear<integrate::gear_position_only>,
                                              boundary::box_walls, neighbor::brute_force>;

}  // namespace

TEST_CASE_TEMPLATE("composition: columns settle at the normal law's heights, a sliding disc ends rolling", C,
                   hertz_viscous_gear, linear_spring_gear, hertz_viscous_rk4, hertz_spring_verlet,
                   hertz_viscous_gear_periodic, linear_viscous_gear_brute) {
    const double g = 9.81, dt = 1e-5, gap = 3e-4;
    typename C::sim sim({glass}, pair_table<typename C::model::pair_parameters>(1, C::parameters()),
                        C::make_boundary());
    const body_model sphere;
    auto& p = sim.particles();
    // Columns (bottom, top) at x = 0.04 and x = 0.08.
    const double column_x[2] = {0.04, 0.08};
    const double bottom_r[2] = {0.005, 0.006}, top_r[2] = {0.004, 0.0045};
    for (int c = 0; c < 2; ++c) {
        p.add(Eigen::Vector2d(column_x[c], bottom_r[c] + gap), bottom_r[c], 2500, 0, sphere);
        p.add(Eigen::Vector2d(column_x[c], 2 * bottom_r[c] + top_r[c] + 3 * gap), top_r[c], 2500, 0, sphere);
    }
    // The roller starts resting on the floor (static overlap), sliding at v0, no spin.
    const double roller_r = 0.005, v0 = 0.05, roller_mass = sphere.mass(roller_r, 2500);
    const double roller_x = C::periodic ? 0.125 : 0.095;  // rolls about 2.2 cm
    const std::size_t roller = p.add(Eigen::Vector2d(roller_x, roller_r - C::overlap_under(roller_mass * g, roller_r)),
                                     roller_r, 2500, 0, sphere, Eigen::Vector2d(v0, 0.0));
    sim.initialize(dt);

    auto total_energy = [&sim] { return sim.kinetic_energy() + sim.gravitational_energy() + sim.elastic_energy(); };
    const double e0 = total_energy();
    double max_energy = e0;
    std::size_t max_pairs = 0;
    bool crossed_seam = false;
    double last_x = p.position[roller].x();
    const auto steps = static_cast<std::uint64_t>(std::llround(0.6 / dt));
    for (std::uint64_t s = 0; s < steps; ++s) {
        sim.step();
        if (s % 10 == 0) {
            max_energy = std::max(max_energy, total_energy());
            max_pairs = std::max(max_pairs, sim.touching_pairs());
        }
        if (p.position[roller].x() < last_x - 0.5 * width) crossed_seam = true;
        last_x = p.position[roller].x();
    }
    CHECK(max_pairs == 2);  // the columns' pair contacts
    CHECK(crossed_seam == C::periodic);
    // Dissipative laws never create energy (Cundall-Strack's spring energy, not counted in
    // elastic_energy(), is below 1e-9 J here).
    CHECK(max_energy <= e0 + 1e-9);
    CHECK(total_energy() < e0);

    // Columns at rest, at the heights of the normal law.
    for (int c = 0; c < 2; ++c) {
        CAPTURE(c);
        const std::size_t b = 2 * c, t = 2 * c + 1;
        const double top_weight = p.mass[t] * g, both = (p.mass[b] + p.mass[t]) * g;
        const double bottom_y = bottom_r[c] - C::overlap_under(both, bottom_r[c]);
        const double pair_r = bottom_r[c] * top_r[c] / (bottom_r[c] + top_r[c]);
        const double top_y = bottom_y + bottom_r[c] + top_r[c] - C::overlap_under(top_weight, pair_r);
        CHECK(p.position[b].y() == doctest::Approx(bottom_y).epsilon(1e-9));
        CHECK(p.position[t].y() == doctest::Approx(top_y).epsilon(1e-9));
        CHECK(p.position[b].x() == column_x[c]);  // exactly aligned: no sideways force at all
        CHECK(p.position[t].x() == column_x[c]);
        for (std::size_t i : {b, t}) {
            CHECK(p.velocity[i].norm() < 1e-9);
            CHECK(p.force[i].norm() < 1e-6 * p.mass[i] * g);  // force balance
        }
    }
    // The roller rolls without slipping at the speed angular momentum about the contact allows.
    const double arm = roller_r - 0.5 * (roller_r - p.position[roller].y());
    const double inertia_ratio = 1.0 / (p.inverse_inertia[roller] * p.mass[roller] * arm * arm);
    const double v = p.velocity[roller].x();
    CHECK(v == doctest::Approx(v0 / (1.0 + inertia_ratio)).epsilon(1e-4));
    CHECK(v + p.angular_velocity[roller] * arm == doctest::Approx(0.0).scale(v0).epsilon(1e-4));
    CHECK(std::abs(p.velocity[roller].y()) < 1e-6);
    // Total vertical momentum is zero at rest; horizontal momentum is the roller's alone.
    Eigen::Vector2d momentum = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) momentum += p.mass[i] * p.velocity[i];
    CHECK(momentum.x() == doctest::Approx(p.mass[roller] * v).epsilon(1e-9));
    CHECK(std::abs(momentum.y()) < 1e-6 * p.mass[roller] * v0);
}
