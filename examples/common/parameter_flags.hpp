#pragma once
// The library's parameter names (talus::invalid_parameter::parameter(), e.g. "young modulus") and
// the flags that set them: one table, so that every program names the same flag for the same
// refusal.

#include <talus/core/error.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace talus_programs {

struct parameter_flag {
    std::string_view parameter, flag;
};

/// The experiment's parameters (run_settings, bed_spec, constants, the bed file) as flags.
inline constexpr parameter_flag parameter_flags[] = {
    {"amplitude", "--amplitude"},
    {"frequency", "--frequency"},
    {"speed", "--speed"},
    {"ramp time", "--ramp-time"},
    {"duration", "--duration"},
    {"dt", "--dt"},
    {"sample every", "--sample-every"},
    {"initial window", "--initial-window"},
    {"threads", "--threads"},
    {"checkpoint every", "--checkpoint-every"},
    {"bed", "--bed"},
    {"particles", "--particles"},
    {"width", "--width"},
    {"depth", "--depth"},
    {"intruder x", "--intruder-x"},
    {"depth tolerance", "--depth-tolerance"},
    {"intruder diameter", "--intruder-diameter"},
    {"young modulus", "--young-modulus"},
    {"intruder young modulus", "--intruder-young-modulus"},
    {"kick", "--kick"},
    {"damping time", "--damping-time"},
    {"dashpot damping", "--dashpot-damping"},
    {"tangential stiffness", "--tangential-stiffness"},
};

/// The cavity model's parameters (talus::intruder::cavity_model::validate) as phase_diagram's
/// --theory-* flags.
inline constexpr parameter_flag cavity_parameter_flags[] = {
    {"intruder_diameter", "--theory-D"}, {"gravity", "--theory-g"},       {"intruder_mass", "--theory-M"},
    {"alpha", "--theory-alpha"},         {"epsilon", "--theory-epsilon"}, {"mobilising_force", "--theory-phi"},
};

/// The flag `table` gives `parameter`, if any.
inline std::optional<std::string> flag_for(std::string_view parameter,
                                           std::span<const parameter_flag> table = parameter_flags) {
    for (const auto& entry : table)
        if (entry.parameter == parameter) return std::string(entry.flag);
    return std::nullopt;
}

/// The library's refusal ("young modulus: must be ...") with its parameter spelled as the flag
/// `table` gives it, when the program has that flag (`has_flag(flag)`); otherwise as written (a
/// parameter that is already a flag, a bed file's line).
template <class HasFlag>
std::string with_flag(const talus::invalid_parameter& e, HasFlag&& has_flag,
                      std::span<const parameter_flag> table = parameter_flags) {
    const auto flag = flag_for(e.parameter(), table);
    if (!flag || !has_flag(*flag)) return e.what();
    return *flag + std::string(e.what()).substr(e.parameter().size());
}

}  // namespace talus_programs
