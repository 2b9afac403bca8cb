#pragma once
// Shared by the must-not-compile cases: a valid set of policies, so each case changes one.
// Only the headers needed (the umbrella header takes three times as long to compile).
#ifdef TALUS_SINGLE_HEADER
#include <talus/talus.hpp>
#else
#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/neighbor/verlet_list.hpp>
#endif

namespace compile_test {
using space = talus::space2;
using contact = talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::viscous_coulomb>;
using integrator = talus::integrate::gear<>;
using boundary = talus::boundary::box_walls;
using driver = talus::drive::oscillating;
}  // namespace compile_test
