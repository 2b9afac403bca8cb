// Must not compile: odeint_velocity_verlet keeps its last acceleration inside Boost's stepper, so a
// simulation stepped by it is not an io::checkpointable_simulation and save_checkpoint refuses it.
#include "common.hpp"

#ifndef TALUS_SINGLE_HEADER
#include <talus/integrate/odeint.hpp>
#include <talus/io/checkpoint.hpp>
#endif

using verlet_sim =
    talus::simulation<compile_test::space, compile_test::contact, talus::integrate::odeint_velocity_verlet,
                      compile_test::boundary, compile_test::driver>;

int main() {
    verlet_sim sim;
    talus::io::save_checkpoint(sim, "run.checkpoint");
    return 0;
}
