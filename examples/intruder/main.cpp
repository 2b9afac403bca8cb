// intruder: the paper's experiment in one command (Huang, Ran, Blumenfeld, "Vertical dynamics of a
// horizontally-oscillating active object in a 2D granular medium").
//
// The model is one type: the policies below are the paper's. A variant is one alias away, e.g.
//   talus::intruder::intruder_simulation<talus::intruder::paper_contact, talus::integrate::odeint_rk4>
//   talus::intruder::intruder_simulation<
//       talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::cundall_strack>>
// Everything else (flags, bed, outputs, pictures) is in the headers intruder_app.hpp lists; see
// docs/intruder.md.

#include "intruder_app.hpp"

#include <talus/boundary/box.hpp>
#include <talus/contact/hertz_viscoelastic.hpp>
#include <talus/contact/model.hpp>
#include <talus/contact/viscous_coulomb.hpp>
#include <talus/drive/drivers.hpp>
#include <talus/engine/simulation.hpp>
#include <talus/integrate/gear.hpp>
#include <talus/integrate/verlet_implicit_friction.hpp>
#include <talus/intruder/system.hpp>

// Viscoelastic Hertz + viscous tangential force capped by Coulomb friction, 6-value Gear, a floor
// and two side walls, the intruder driven at v_x = A sin(2 pi f t) with y and rotation free.
using paper_model =
    talus::simulation<talus::space2,
                      talus::contact::model<talus::contact::hertz_viscoelastic, talus::contact::viscous_coulomb>,
                      talus::integrate::gear<>, talus::boundary::box_walls, talus::drive::oscillating>;
static_assert(std::is_same_v<paper_model, talus::intruder::paper_simulation>);

// The same model with the tangential force integrated implicitly (--integrator verlet-implicit).
using implicit_model = talus::intruder::implicit_friction_simulation;

int main(int argc, char** argv) {
    if (talus_programs::integrator_flag(argc, argv) == "verlet-implicit")
        return intruder_app::run<implicit_model>(
            argc, argv, "hertz_viscoelastic + viscous_coulomb, verlet-implicit-friction, box_walls, oscillating");
    return intruder_app::run<paper_model>(argc, argv,
                                          "hertz_viscoelastic + viscous_coulomb, gear6, box_walls, oscillating");
}
