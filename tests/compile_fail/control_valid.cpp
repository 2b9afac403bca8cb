// Control: must compile. The same policies as the must-not-compile cases, all valid, so the
// harness is shown to tell a good alias from a bad one. Every normal law composed with every
// tangential law models contact_model (its make_cache and has_history included).
#include "common.hpp"

#ifndef TALUS_SINGLE_HEADER
#include <talus/contact/cundall_strack.hpp>
#include <talus/contact/linear_spring_dashpot.hpp>
#endif

namespace contact = talus::contact;
static_assert(contact::contact_model<contact::model<contact::hertz_viscoelastic, contact::viscous_coulomb>>);
static_assert(contact::contact_model<contact::model<contact::hertz_viscoelastic, contact::cundall_strack>>);
static_assert(contact::contact_model<contact::model<contact::linear_spring_dashpot, contact::viscous_coulomb>>);
static_assert(contact::contact_model<contact::model<contact::linear_spring_dashpot, contact::cundall_strack>>);
static_assert(talus::space_type<talus::space2> && talus::space_type<talus::space3>);

using good = talus::simulation<compile_test::space, compile_test::contact, compile_test::integrator,
                               compile_test::boundary, compile_test::driver>;

int main() {
    good sim;
    return static_cast<int>(sim.time());
}
