#pragma once
/// \file
/// Boundary concept.
///
/// ## Boundary
/// Walls are planes that touch particles through the same contact law as particle pairs, the
/// wall taken as infinite radius and mass (effective radius and mass = the particle's).
/// Associated types: none.
/// Valid expressions (`b` a const boundary, `x` a position, `r` a radius, `f` a visitor
/// `f(std::size_t wall, double overlap, const Vector& normal)` where `normal` is the unit vector
/// from the particle centre towards the wall)
/// - `b.wall_count()` -> `std::size_t`       number of wall slots (for contact history)
/// - `b.for_each_wall_contact(x, r, f)`      calls `f` for each wall the particle overlaps
/// - `b.periodicity()` -> `periodic_axes`    periodic axes and their intervals
/// - `b.wall_material()` -> `std::uint16_t`  material index of the walls
/// Models: `box_walls`, `periodic_x`, `open`.

#include <talus/core/periodic.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cstddef>
#include <cstdint>

namespace talus::boundary {

/// The visitor shape `for_each_wall_contact` must accept (used only to state the concept).
struct wall_visitor_archetype {
    void operator()(std::size_t, double, const Eigen::Vector2d&) const {}
};

template <class B>
concept boundary = requires(const B& b, const Eigen::Vector2d& x, double r, wall_visitor_archetype f) {
    { b.wall_count() } -> std::convertible_to<std::size_t>;
    b.for_each_wall_contact(x, r, f);
    { b.periodicity() } -> std::same_as<periodic_axes>;
    { b.wall_material() } -> std::convertible_to<std::uint16_t>;
};

}  // namespace talus::boundary
