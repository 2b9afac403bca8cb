#pragma once
// What a refusal says: the parameter a talus::invalid_parameter names and its message, for the
// validation tests; and the non-finite values they feed in.
#include "talus_include.hpp"  // talus::invalid_parameter, from the tree or the amalgamation

#include <limits>
#include <string>
#include <utility>

namespace talus_test {

/// The parameter an invalid_parameter names, and its message ("" when nothing is thrown).
template <class F>
std::pair<std::string, std::string> refusal(F&& f) {
    try {
        f();
    } catch (const talus::invalid_parameter& e) {
        return {e.parameter(), e.what()};
    }
    return {};
}

inline const double not_a_number = std::numeric_limits<double>::quiet_NaN();
inline const double inf = std::numeric_limits<double>::infinity();

}  // namespace talus_test
