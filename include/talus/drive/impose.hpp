#pragma once
// The one place where a driver's prescribed values are written into the particles: every
// integrator imposes them after its predictor and corrector (or its drifts) through impose().

#include <talus/core/dof.hpp>
#include <talus/drive/concepts.hpp>

#include <cstddef>

namespace talus::drive {

/// What impose() writes: the prescribed coordinates and their rates, or the rates only.
enum class imposed { coordinates_and_rates, rates };

/// Sets every degree of freedom `driver` prescribes in `p` to its value at time t.
template <class Driver, class Space>
void impose(const Driver& driver, particle_set<Space>& p, double t, imposed what = imposed::coordinates_and_rates) {
    for (std::size_t k = 0; k < driver.constraint_count(); ++k) {
        const auto c = driver.constraint(k);
        const auto x = driver.kinematics(k, t);
        if (what == imposed::coordinates_and_rates) coordinate(p, c.particle, c.dof) = x[0];
        rate(p, c.particle, c.dof) = x[1];
    }
}

}  // namespace talus::drive
