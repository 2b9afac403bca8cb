#pragma once
// Drivers: none, fixed particles, prescribed velocity on chosen degrees of freedom.

#include <talus/core/error.hpp>
#include <talus/drive/concepts.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace talus::drive {

namespace detail {
template <class Space>
double coordinate(const particle_set<Space>& p, std::size_t i, int dof) {
    if (dof < Space::dim) return p.position[i][dof];
    return angular_component(p.angle[i], dof - Space::dim);
}
}  // namespace detail

/// Nothing prescribed.
struct none {
    template <class Space>
    void bind(const particle_set<Space>&, double) {}
    std::size_t constraint_count() const noexcept { return 0; }
    drive::constraint constraint(std::size_t) const {
        throw invalid_parameter("constraint index", "driver none has none");
    }
    std::array<double, 6> kinematics(std::size_t, double) const { return {}; }
};

/// Particles held fixed in every degree of freedom at their positions at `bind`.
class fixed {
public:
    fixed() = default;
    explicit fixed(std::vector<std::size_t> particles) : particles_(std::move(particles)) {}

    template <class Space>
    void bind(const particle_set<Space>& p, double) {
        constraints_.clear();
        values_.clear();
        for (std::size_t i : particles_) {
            if (i >= p.size()) throw invalid_parameter("fixed particle index", std::to_string(i) + " out of range");
            for (int dof = 0; dof < Space::dof; ++dof) {
                constraints_.push_back({i, dof});
                values_.push_back(detail::coordinate(p, i, dof));
            }
        }
    }
    std::size_t constraint_count() const noexcept { return constraints_.size(); }
    drive::constraint constraint(std::size_t k) const { return constraints_[k]; }
    std::array<double, 6> kinematics(std::size_t k, double) const { return {values_[k], 0, 0, 0, 0, 0}; }

private:
    std::vector<std::size_t> particles_;
    std::vector<drive::constraint> constraints_;
    std::vector<double> values_;
};

/// v(t) = A sin(2 pi f (t - t0)), starting at rest displacement at t0: the strokes span
/// [0, 2A/w]. With first_half_stroke = 1/2 the first half period runs at half the speed, so that
/// the strokes afterwards span [-A/w, A/w], centred on the start (x = -A/w cos w t).
/// `derivatives(t)` returns displacement since t0 and d^k x/dt^k for k = 1..5.
struct sinusoid {
    double amplitude = 0.0;          ///< A [m/s]
    double frequency = 0.0;          ///< f [Hz]
    double start_time = 0.0;         ///< t0 [s]
    double first_half_stroke = 1.0;  ///< the velocity's scale over the first half period

    std::array<double, 6> derivatives(double t) const {
        const double w = 2.0 * std::numbers::pi * frequency;
        const double s = std::sin(w * (t - start_time));
        const double c = std::cos(w * (t - start_time));
        const double a = amplitude;
        if (w == 0.0) return {0, 0, 0, 0, 0, 0};
        double k = a, offset = 0.0;  // this half period's speed, and the first stroke's shortfall
        if (first_half_stroke != 1.0) {
            if (w * (t - start_time) < std::numbers::pi) k = first_half_stroke * a;
            else offset = (first_half_stroke - 1.0) * 2.0 * a / w;
        }
        return {k / w * (1.0 - c) + offset, k * s, k * w * c, -k * w * w * s, -k * w * w * w * c,
                k * w * w * w * w * s};
    }
};

/// Velocity v from t0, reached through a half-cosine ramp over `ramp_time`:
/// v = v_end (1 - cos(pi (t - t0) / ramp_time)) / 2 while ramping, so the acceleration starts and
/// ends at zero (peak pi v_end / (2 ramp_time)); `ramp_time` 0 starts at v_end at once.
/// With a ramp nothing moves before t0. Displacement after the ramp: v_end (t - t0 - ramp_time / 2).
struct constant_velocity {
    double velocity = 0.0;    ///< v_end [m/s] (or [rad/s])
    double start_time = 0.0;  ///< t0 [s]
    double ramp_time = 0.0;   ///< [s]

    std::array<double, 6> derivatives(double t) const {
        const double s = t - start_time, v = velocity;
        if (ramp_time <= 0.0) return {v * s, v, 0, 0, 0, 0};
        if (s <= 0.0) return {0, 0, 0, 0, 0, 0};
        if (s >= ramp_time) return {v * (s - 0.5 * ramp_time), v, 0, 0, 0, 0};
        const double k = std::numbers::pi / ramp_time, sn = std::sin(k * s), cs = std::cos(k * s), h = 0.5 * v;
        return {h * (s - sn / k), h * (1.0 - cs),      h * k * sn,
                h * k * k * cs,   -h * k * k * k * sn, -h * k * k * k * k * cs};
    }
};

/// Profile concept: `p.derivatives(t)` -> std::array<double, 6> (displacement, then derivatives).
template <class P>
concept velocity_profile = requires(const P& p, double t) {
    { p.derivatives(t) } -> std::same_as<std::array<double, 6>>;
};

/// Prescribes one degree of freedom of one particle by a profile; the others stay free.
/// The intruder: `prescribed_velocity<sinusoid>{index, 0, {A, f}}` drives x, leaves y and rotation free.
template <velocity_profile Profile>
class prescribed_velocity {
public:
    using profile_type = Profile;

    prescribed_velocity() = default;
    prescribed_velocity(std::size_t particle, int dof, Profile profile) : c_{particle, dof}, profile_(profile) {}

    template <class Space>
    void bind(const particle_set<Space>& p, double t) {
        if (c_.particle >= p.size())
            throw invalid_parameter("driven particle index", std::to_string(c_.particle) + " out of range");
        if (c_.dof < 0 || c_.dof >= Space::dof)
            throw invalid_parameter("driven degree of freedom", std::to_string(c_.dof) + " out of range");
        reference_ = detail::coordinate(p, c_.particle, c_.dof) - profile_.derivatives(t)[0];
    }
    std::size_t constraint_count() const noexcept { return 1; }
    drive::constraint constraint(std::size_t) const { return c_; }
    std::array<double, 6> kinematics(std::size_t, double t) const {
        auto k = profile_.derivatives(t);
        k[0] += reference_;
        return k;
    }
    const Profile& profile() const noexcept { return profile_; }
    Profile& profile() noexcept { return profile_; }
    std::size_t particle() const noexcept { return c_.particle; }
    /// Reference coordinate such that value(t) = reference + displacement(t).
    double reference() const noexcept { return reference_; }
    void set_reference(double r) noexcept { reference_ = r; }

private:
    drive::constraint c_{0, 0};
    Profile profile_{};
    double reference_ = 0.0;
};

/// The paper's intruder drive: v_x = A sin(2 pi f t).
using oscillating = prescribed_velocity<sinusoid>;

/// A one-way drag: v_x rises smoothly to a constant velocity and stays there.
using drag = prescribed_velocity<constant_velocity>;

}  // namespace talus::drive
