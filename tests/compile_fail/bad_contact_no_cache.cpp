// Must not compile: a contact model with every type but no make_cache (contact::contact_model).
// Without the requirement the alias compiled and failed later, deep in simulation::initialize.
#include "common.hpp"

struct without_make_cache {
    using base = compile_test::contact;
    using normal = base::normal;
    using tangential = base::tangential;
    using pair_parameters = base::pair_parameters;
    using pair_cache = base::pair_cache;
    template <class Vector>
    using history = base::history<Vector>;
    static constexpr bool has_history = base::has_history;
};

using bad = talus::simulation<compile_test::space, without_make_cache, compile_test::integrator, compile_test::boundary,
                              compile_test::driver>;

int main() {
    bad sim;
    return static_cast<int>(sim.time());
}
