// Must not compile: a scalar is not a space; the space is talus::space2 or space3 (talus::space_type).
#include "common.hpp"

using bad = talus::simulation<int, compile_test::contact, compile_test::integrator, compile_test::boundary,
                              compile_test::driver>;

int main() {
    bad sim;
    return static_cast<int>(sim.time());
}
