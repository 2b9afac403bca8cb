#pragma once
// Umbrella header: the framework (policies, engine, integrators, I/O, the runner, contact
// theory). The paper's experiment is a module over it: <talus/intruder.hpp>. Research codes that
// care about compile time should include the specific headers they use instead.

#include <talus/boundary/box.hpp>
#include <talus/contact/cundall_strack.hpp>
#include <talus/contact/hertz_dashpot.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/kernels/hertz_coulomb_2d.hpp>
#include <talus/contact/kernels/kernel.hpp>
#include <talus/contact/linear_spring_dashpot.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/core/hash.hpp>
#include <talus/core/spatial_sort.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/drive/impose.hpp>
#include <talus/engine/contact_list.hpp>
#include <talus/engine/contact_pass.hpp>
#include <talus/engine/diagnostics.hpp>
#include <talus/engine/health.hpp>
#include <talus/engine/range_pass.hpp>
#include <talus/engine/run_state.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/engine/thread_partition.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/integrate/gear_block.hpp>
#include <talus/integrate/odeint.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/io/archive.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/checkpoint.hpp>
#include <talus/io/checkpoint_extra.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/lammps_data.hpp>
#include <talus/io/lammps_data_format.hpp>
#include <talus/io/lammps_data_read.hpp>
#include <talus/io/lammps_dump.hpp>
#include <talus/io/vtk.hpp>
#include <talus/neighbor/brute_force.hpp>
#include <talus/neighbor/verlet_list.hpp>
#include <talus/run/concepts.hpp>
#include <talus/run/observers.hpp>
#include <talus/run/runner.hpp>
#include <talus/theory/hertz.hpp>
#include <talus/theory/time_step.hpp>
#include <talus/version.hpp>
