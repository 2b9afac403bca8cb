// Harness check: a template whose parameter is unconstrained fails deep in its body, one error per
// use (as simulation<int, ...> did before Space was constrained: 18 error lines). Its test passes
// only if the error-line bound rejects this output, so the suite shows the bound is enforced.
#include "common.hpp"

template <class Space>
struct unconstrained_user {
    typename Space::vector position;
    typename Space::vector velocity;
    typename Space::vector force;
    typename Space::angular angle;
    typename Space::angular angular_velocity;
    typename Space::angular torque;
    typename Space::vector displacement;
    typename Space::vector acceleration;
    typename Space::angular angular_acceleration;
    typename Space::angular rotation;
};

int main() {
    unconstrained_user<int> user;
    return static_cast<int>(sizeof(user));
}
