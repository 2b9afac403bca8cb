// Must not compile: the intruder module's runner drives the intruder only by a profile it knows how to make
// from a run_settings (intruder::intruder_motion<Profile>; intruder::intruder_system).
#ifdef TALUS_SINGLE_HEADER
#include <talus/intruder.hpp>
#else
#include <talus/intruder/experiment.hpp>
#endif

#include <array>

struct ramp_and_hold {  // a velocity profile without an intruder_motion
    std::array<double, 6> derivatives(double) const { return {}; }
};
using bad = talus::intruder::intruder_simulation<talus::intruder::paper_contact, talus::integrate::gear<>,
                                                 talus::neighbor::verlet_list,
                                                 talus::drive::prescribed_velocity<ramp_and_hold>>;

int main() {
    const auto result = talus::intruder::run_experiment<bad>({}, {}, {});
    return static_cast<int>(result.steps);
}
