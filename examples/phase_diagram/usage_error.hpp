#pragma once
// Bad input: one line naming the flag, exit code 2; the library's refusals spelled as the flags.
#include "../common/command_line.hpp"
#include "../common/parameter_flags.hpp"

#include <talus/core/error.hpp>

#include <stdexcept>
#include <string>

namespace phase_diagram {

struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The library's "parameter: problem" with the parameter spelled as this program's flag, from the
/// one table (common/parameter_flags.hpp): "young modulus" -> --young-modulus; the cavity model's
/// parameters -> --theory-D, -g, -M, -alpha, -epsilon, -phi. A parameter the table does not list
/// is one of this program's own, already named as its flag less the dashes.
inline usage_error flag_error(const talus::invalid_parameter& e, bool theory = false) {
    const std::string flag =
        theory ? talus_programs::flag_for(e.parameter(), talus_programs::cavity_parameter_flags)
                     .value_or("--theory-" + e.parameter())
               : talus_programs::flag_for(e.parameter()).value_or(talus_programs::flag_spelling(e.parameter()));
    return usage_error(flag + std::string(e.what()).substr(e.parameter().size()));
}

}  // namespace phase_diagram
