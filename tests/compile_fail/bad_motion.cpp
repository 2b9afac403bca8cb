// Must not compile: the scenario runner drives the intruder only by a profile it knows how to make
// from a drive_spec (scenario::intruder_motion<Profile>; scenario::intruder_system).
#ifdef TALUS_SINGLE_HEADER
#include <talus/talus.hpp>
#else
#include <talus/scenario/experiment.hpp>
#endif

#include <array>

struct ramp_and_hold {  // a velocity profile without an intruder_motion
    std::array<double, 6> derivatives(double) const { return {}; }
};
using bad = talus::scenario::intruder_simulation<talus::scenario::paper_contact, talus::integrate::gear<>,
                                                 talus::neighbor::verlet_list, talus::drive::prescribed_velocity<ramp_and_hold>>;

int main() {
    const auto result = talus::scenario::run_experiment<bad>({}, {}, {});
    return static_cast<int>(result.steps);
}
