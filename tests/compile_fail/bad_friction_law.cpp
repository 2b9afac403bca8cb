// Must not compile: verlet_implicit_friction solves the tangential force itself and needs a law it
// can solve (contact::implicit_tangential_law); Cundall-Strack's tangential spring is not one
// (integrate::integrator_for<Integrator, Contact>, reported at the alias).
#include "common.hpp"

#include <talus/contact/cundall_strack.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>

using spring_contact = talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::cundall_strack>;
using bad = talus::simulation<compile_test::space, spring_contact, talus::integrate::verlet_implicit_friction,
                              compile_test::boundary, compile_test::driver>;

int main() {
    bad sim;
    return static_cast<int>(sim.time());
}
