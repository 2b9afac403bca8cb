#pragma once
// One exception type for bad input: the message names the offending parameter.

#include <talus/core/format_number.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace talus {

/// Thrown when a parameter is invalid. `what()` is one line naming the parameter.
class invalid_parameter : public std::invalid_argument {
public:
    invalid_parameter(const std::string& parameter, const std::string& problem)
        : std::invalid_argument(parameter + ": " + problem), parameter_(parameter) {}
    const std::string& parameter() const noexcept { return parameter_; }

private:
    std::string parameter_;
};

/// Thrown when a simulation blows up (non-finite state, runaway overlap).
class simulation_failure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The checks every validate() uses, so each refusal of a number reads alike and names the value
// exactly as given.

inline void require_positive(const std::string& parameter, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
        throw invalid_parameter(parameter, "must be positive and finite, got " + format_number(value));
}

inline void require_non_negative(const std::string& parameter, double value) {
    if (!(value >= 0.0) || !std::isfinite(value))
        throw invalid_parameter(parameter, "must be finite and not negative, got " + format_number(value));
}

inline void require_finite(const std::string& parameter, double value) {
    if (!std::isfinite(value)) throw invalid_parameter(parameter, "must be finite, got " + format_number(value));
}

}  // namespace talus
