#pragma once
/// \file
/// Contact kernels: how the engine evaluates a contact model's pair forces.
///
/// A contact model names its kernel (`Model::kernel`; `contact::model<N, T>` takes
/// `kernel_for<N, T>::type`); `kernel_of<Model>` is it, or `kernels::generic` for a model that
/// names none. The engine special-cases no law: it runs a packed_2d_kernel in 2D when the model's
/// kernel is one and its laws keep no contact history (a packed kernel carries none), and
/// otherwise the laws' own force functions, one contact at a time.
///
/// ## Packed2DKernel
/// Associated types: none.
/// Valid expressions (`c` a pointer to contact entries with members `i`, `j` (std::uint32_t) and
/// the model's `cache`; `a` a flat_2d; `b`, `e`, `j_end` indices; `index` a pointer or null)
/// - `K::contacts<Periodic, Output>(c, a, b, e, index, j_end)` -> std::size_t: adds the forces and
///   torques of contacts [b, e) (c[index[k]] when index is non-null) as `Output` says, with the
///   bits of the generic kernel; returns how many touch.
/// Models: `kernels::hertz_coulomb_2d` (contact/kernels/hertz_coulomb_2d.hpp).

#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>

namespace talus::contact {

namespace kernels {

/// The laws' own force functions, one contact at a time (every model can use it).
struct generic {};

/// Flat views of the 2D particle arrays the kernels read (x, v, w, rad) and add to (f, tq);
/// `period`: the length of the periodic x axis (when there is one).
struct flat_2d {
    const double* x;
    const double* v;
    const double* w;
    const double* rad;
    double* f;
    double* tq;
    double period;
};

/// Where a packed kernel's results go: scatter: added to the forces and torques at once, in
/// contact order; scatter_own: the same, but the j of a contact is skipped when j >= j_end (it
/// belongs to another thread's range); scatter_second: only j's share.
enum class packed_output { scatter, scatter_own, scatter_second };

/// Contacts per batch of touching_contacts (their results stay in L1).
inline constexpr std::size_t packed_chunk = 256;

/// The indices of the touching contacts among [from, to) of `c` into `touching` (at most
/// packed_chunk); returns how many. Branch-free: every index is written, the count advances
/// only for a touching pair.
template <bool Periodic, class Entry>
[[gnu::always_inline]] inline std::size_t touching_contacts(const Entry* c, const flat_2d& a, std::size_t from,
                                                            std::size_t to, std::uint32_t* touching) {
    std::size_t m = 0;
    for (std::size_t k = from; k < to; ++k) {
        const std::size_t i = c[k].i, j = c[k].j;
        double dx = a.x[2 * j] - a.x[2 * i];
        const double dy = a.x[2 * j + 1] - a.x[2 * i + 1];
        if constexpr (Periodic) dx -= a.period * std::nearbyint(dx / a.period);
        const double reach = a.rad[i] + a.rad[j];
        touching[m] = static_cast<std::uint32_t>(k);
        m += !(dx * dx + dy * dy >= reach * reach);
    }
    return m;
}

namespace detail {
struct entry_archetype {
    std::uint32_t i, j;
};
}  // namespace detail

template <class K>
concept packed_2d_kernel =
    requires(const detail::entry_archetype* c, const flat_2d& a, std::size_t k, const std::uint32_t* index) {
        { K::template contacts<false, packed_output::scatter>(c, a, k, k, index, k) } -> std::same_as<std::size_t>;
    };

}  // namespace kernels

/// The kernel of the pair of laws (Normal, Tangential): generic unless a kernel says otherwise.
template <class Normal, class Tangential>
struct kernel_for {
    using type = kernels::generic;
};

/// The kernel a contact model names (`Model::kernel`), or kernels::generic.
template <class Model>
struct kernel_of_model {
    using type = kernels::generic;
};
template <class Model>
    requires requires { typename Model::kernel; }
struct kernel_of_model<Model> {
    using type = typename Model::kernel;
};
template <class Model>
using kernel_of = typename kernel_of_model<Model>::type;

}  // namespace talus::contact
