#pragma once
// Materials (elastic constants, density) and symmetric per-material-pair tables.

#include <talus/core/error.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace talus {

/// Poisson's ratio of a stable isotropic elastic solid lies in (-1, 0.5).
inline void require_poisson_ratio(const std::string& parameter, double poisson_ratio) {
    require_in_interval(parameter, poisson_ratio, -1.0, 0.5, interval_ends::open);
}

/// Bulk properties of a particle or wall material (SI units).
struct material {
    std::string name;
    double young_modulus = 5e6;   ///< E [Pa]
    double poisson_ratio = 0.45;  ///< nu, in (-1, 0.5)
    double density = 2500.0;      ///< [kg/m^3]

    void validate() const {
        const std::string p = name.empty() ? std::string("material") : "material '" + name + "'";
        require_positive(p + " young_modulus", young_modulus);
        require_positive(p + " density", density);
        require_poisson_ratio(p + " poisson_ratio", poisson_ratio);
    }
};

/// Hertz effective modulus E* of two materials: 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2.
inline double effective_modulus(const material& a, const material& b) {
    return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.young_modulus +
                  (1.0 - b.poisson_ratio * b.poisson_ratio) / b.young_modulus);
}

/// A symmetric table indexed by two material indices: value(i, j) == value(j, i).
template <class Value>
class pair_table {
public:
    pair_table() = default;
    explicit pair_table(std::size_t material_count, const Value& fill = Value{})
        : n_(material_count), values_(material_count * material_count, fill) {}

    std::size_t size() const noexcept { return n_; }

    /// Sets the entry for (i, j) and (j, i).
    void set(std::size_t i, std::size_t j, const Value& v) {
        check(i, j);
        values_[i * n_ + j] = v;
        values_[j * n_ + i] = v;
    }
    const Value& operator()(std::size_t i, std::size_t j) const {
        check(i, j);
        return values_[i * n_ + j];
    }

private:
    void check(std::size_t i, std::size_t j) const {
        if (i >= n_ || j >= n_) {
            throw invalid_parameter("material index",
                                    "out of range of the pair table (" + std::to_string(n_) + " materials)");
        }
    }
    std::size_t n_ = 0;
    std::vector<Value> values_;
};

}  // namespace talus
