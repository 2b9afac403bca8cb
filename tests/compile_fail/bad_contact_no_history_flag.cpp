// Must not compile: a contact model without the has_history constant (contact::contact_model).
// Without the requirement the alias failed inside simulation's body, not naming the concept.
#include "common.hpp"

struct without_has_history {
    using base = compile_test::contact;
    using normal = base::normal;
    using tangential = base::tangential;
    using pair_parameters = base::pair_parameters;
    using pair_cache = base::pair_cache;
    template <class Vector>
    using history = base::history<Vector>;
    static pair_cache make_cache(const talus::contact::pair_info& info, const pair_parameters& p) {
        return base::make_cache(info, p);
    }
};

using bad = talus::simulation<compile_test::space, without_has_history, compile_test::integrator,
                              compile_test::boundary, compile_test::driver>;

int main() {
    bad sim;
    return static_cast<int>(sim.time());
}
