#pragma once
// contact::model<Normal, Tangential>: any normal law composed with any tangential law.

#include <talus/contact/concepts.hpp>
#include <talus/contact/kernels/hertz_coulomb_2d.hpp>  // the kernel_for of the paper's pair of laws
#include <talus/contact/kernels/kernel.hpp>

namespace talus::contact {

template <normal_law Normal, tangential_law Tangential>
struct model {
    using normal = Normal;
    using tangential = Tangential;

    /// What the user sets per material pair.
    struct pair_parameters {
        typename Normal::parameters normal{};
        typename Tangential::parameters tangential{};
    };
    /// What the simulation keeps per candidate contact.
    struct pair_cache {
        typename Normal::pair_cache normal;
        typename Tangential::pair_cache tangential;
    };
    template <class Vector>
    using history = typename Tangential::template history<Vector>;
    static constexpr bool has_history = Tangential::has_history;
    /// How the engine evaluates the pair forces (contact/kernels/kernel.hpp).
    using kernel = typename kernel_for<Normal, Tangential>::type;

    static pair_cache make_cache(const pair_info& info, const pair_parameters& p) {
        return {Normal::make_cache(info, p.normal), Tangential::make_cache(info, p.tangential)};
    }
};

}  // namespace talus::contact
