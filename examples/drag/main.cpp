// drag: the paper's bed and contact physics with the intruder dragged one way, v_x rising through a
// half-cosine ramp to a constant v (y and rotation free): the lift of a dragged intruder, which the
// oscillation's long slow strokes also feel (docs/figures/science/full20k/drag/README.md).
//
// The same program as `intruder` (examples/intruder/intruder_app.hpp; examples/intruder/CMakeLists.txt
// builds this file too): only the motion differs, and with it the drive's flags (--speed,
// --ramp-time). See docs/intruder.md.

#include "../intruder/intruder_app.hpp"

#include <talus/drive/drivers.hpp>
#include <talus/intruder/system.hpp>

// paper_simulation with drive::drag in place of drive::oscillating.
using drag_model = talus::intruder::intruder_simulation<talus::intruder::paper_contact, talus::integrate::gear<>,
                                                        talus::neighbor::verlet_list, talus::drive::drag>;
static_assert(std::is_same_v<drag_model, talus::intruder::drag_simulation>);

// The same with the tangential force integrated implicitly (--integrator verlet-implicit).
using implicit_drag_model =
    talus::intruder::intruder_simulation<talus::intruder::paper_contact, talus::integrate::verlet_implicit_friction,
                                         talus::neighbor::verlet_list, talus::drive::drag>;

int main(int argc, char** argv) {
    if (talus_programs::integrator_flag(argc, argv) == "verlet-implicit")
        return intruder_app::run<implicit_drag_model>(
            argc, argv, "hertz_viscoelastic + viscous_coulomb, verlet-implicit-friction, box_walls, drag", "drag");
    return intruder_app::run<drag_model>(argc, argv, "hertz_viscoelastic + viscous_coulomb, gear6, box_walls, drag",
                                         "drag");
}
