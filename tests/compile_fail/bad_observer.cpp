// Must not compile: an observer without `when()` (run::observer): the runner does not know at
// which steps to call it. One short error naming what is missing.
#include "common.hpp"
#ifndef TALUS_SINGLE_HEADER
#include <talus/run/runner.hpp>
#endif

struct no_schedule {
    template <class Simulation>
    void operator()(const Simulation&) {}
};

int main() {
    talus::simulation<compile_test::space, compile_test::contact, compile_test::integrator, compile_test::boundary,
                      compile_test::driver>
        sim;
    talus::run::run_to(sim, 10, {}, no_schedule{});
    return 0;
}
