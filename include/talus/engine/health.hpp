#pragma once
// Blow-up detection: what simulation::check_health looks for, on the state alone (docs/robustness.md).

#include <talus/core/format_number.hpp>
#include <talus/core/particles.hpp>
#include <talus/core/periodic.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>

namespace talus::engine {

/// The first problem of the state, as one line naming the step, the time, the particle (id and
/// index) and what is wrong; empty when none. Problems: a non-finite position, velocity, angle,
/// angular velocity, force or torque; a particle moving more than `max_overlap_fraction` of its
/// radius per step (it can pass through contacts); a pair overlapping by more than that fraction
/// of the smaller radius, a wall contact by more than that fraction of the radius. `contacts`:
/// the candidate pairs (members i, j); `boundary` a boundary::boundary.
template <class Space, class Contact, class Boundary>
std::string health_problem(const particle_set<Space>& p, std::span<const Contact> contacts, const periodic_axes& axes,
                           const Boundary& boundary, double dt, std::uint64_t step, double time,
                           double max_overlap_fraction) {
    using vector = typename Space::vector;
    using angular = typename Space::angular;
    const auto number = [](double v) { return format_significant(v, 9); };
    const auto where = [&](std::size_t i) {
        return "step " + std::to_string(step) + " (t = " + number(time) + " s): particle id " +
               std::to_string(p.id[i]) + " (index " + std::to_string(i) + ") ";
    };
    const auto finite_vector = [](const vector& v) { return v.allFinite(); };
    const auto finite_angular = [](const angular& a) {
        if constexpr (std::is_same_v<angular, double>) return std::isfinite(a);
        else return a.allFinite();
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
        const char* bad = !finite_vector(p.position[i])            ? "position"
                          : !finite_vector(p.velocity[i])          ? "velocity"
                          : !finite_angular(p.angle[i])            ? "angle"
                          : !finite_angular(p.angular_velocity[i]) ? "angular velocity"
                          : !finite_vector(p.force[i])             ? "force"
                          : !finite_angular(p.torque[i])           ? "torque"
                                                                   : nullptr;
        if (bad) return where(i) + "has a non-finite " + bad;
        // A particle that moves a good part of its radius per step can pass through contacts.
        const double per_step = p.velocity[i].norm() * dt;
        if (per_step > max_overlap_fraction * p.radius[i])
            return where(i) + "moves " + number(per_step) + " m per step (speed " + number(p.velocity[i].norm()) +
                   " m/s), more than " + number(max_overlap_fraction) + " of its radius " + number(p.radius[i]) + " m";
    }
    for (const auto& c : contacts) {
        vector d = p.position[c.j] - p.position[c.i];
        axes.minimum_image(d);
        const double overlap = p.radius[c.i] + p.radius[c.j] - d.norm();
        const double smaller = std::min(p.radius[c.i], p.radius[c.j]);
        if (overlap > max_overlap_fraction * smaller) {
            const std::size_t i = p.radius[c.i] <= p.radius[c.j] ? c.i : c.j, j = c.i + c.j - i;
            return where(i) + "overlaps particle id " + std::to_string(p.id[j]) + " (index " + std::to_string(j) +
                   ") by " + number(overlap) + " m, more than " + number(max_overlap_fraction) + " of its radius " +
                   number(smaller) + " m";
        }
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        std::string problem;
        boundary.for_each_wall_contact(p.position[i], p.radius[i], [&](std::size_t w, double overlap, const vector&) {
            if (problem.empty() && overlap > max_overlap_fraction * p.radius[i])
                problem = where(i) + "overlaps wall " + std::to_string(w) + " by " + number(overlap) +
                          " m, more than " + number(max_overlap_fraction) + " of its radius " + number(p.radius[i]) +
                          " m";
        });
        if (!problem.empty()) return problem;
    }
    return {};
}

}  // namespace talus::engine
