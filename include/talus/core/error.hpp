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

/// An integer count or index in lower..upper, both included ("must lie in 1..1024, got 0").
inline void require_integer_in_range(const std::string& parameter, long long value, long long lower, long long upper) {
    if (value < lower || value > upper)
        throw invalid_parameter(parameter, "must lie in " + std::to_string(lower) + ".." + std::to_string(upper) +
                                               ", got " + std::to_string(value));
}

/// Which ends of an interval belong to it: `closed_open` is [lower, upper).
enum class interval_ends { open, closed, closed_open, open_closed };

/// `value` must lie in the interval from `lower` to `upper` ("must lie in (-1, 0.5), got 0.5");
/// NaN never does.
inline void require_in_interval(const std::string& parameter, double value, double lower, double upper,
                                interval_ends ends) {
    const bool lower_closed = ends == interval_ends::closed || ends == interval_ends::closed_open;
    const bool upper_closed = ends == interval_ends::closed || ends == interval_ends::open_closed;
    const bool above = lower_closed ? value >= lower : value > lower;
    const bool below = upper_closed ? value <= upper : value < upper;
    if (!(above && below))
        throw invalid_parameter(parameter, std::string("must lie in ") + (lower_closed ? "[" : "(") +
                                               format_number(lower) + ", " + format_number(upper) +
                                               (upper_closed ? "]" : ")") + ", got " + format_number(value));
}

}  // namespace talus
