#pragma once
// The simulation types the sweep instantiates: one per --integrator, and --contact lammps-granular's.
#include <talus/intruder.hpp>

namespace phase_diagram {

using simulation_type = talus::intruder::paper_simulation;
using implicit_simulation_type = talus::intruder::implicit_friction_simulation;
// --contact lammps-granular: LAMMPS's form of the law (tools/lammps-intruder.in), verlet-implicit only.
using lammps_law_simulation_type = talus::intruder::intruder_simulation<
    talus::contact::model<talus::contact::hertz_dashpot, talus::contact::viscous_coulomb>,
    talus::integrate::verlet_implicit_friction>;

}  // namespace phase_diagram
