#pragma once
// Bad input: one line naming the flag, exit code 2; the library's refusals spelled as the flags.
#include "../common/command_line.hpp"

#include <talus/core/error.hpp>

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace phase_diagram {

struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The library's "parameter: problem" with the parameter spelled as this program's flag:
/// "young modulus" -> --young-modulus, "intruder x" -> --intruder-x; the cavity model's
/// parameters -> --theory-D, -g, -M, -alpha, -epsilon, -phi.
inline usage_error flag_error(const talus::invalid_parameter& e, bool theory = false) {
    std::string flag = e.parameter();
    if (theory) {
        static const std::vector<std::pair<std::string, std::string>> names{
            {"intruder_diameter", "D"}, {"gravity", "g"}, {"intruder_mass", "M"}, {"mobilising_force", "phi"}};
        for (const auto& [parameter, name] : names)
            if (flag == parameter) flag = name;
        flag = "--theory-" + flag;
    } else {
        flag = talus_programs::flag_spelling(flag);
    }
    return usage_error(flag + std::string(e.what()).substr(e.parameter().size()));
}

}  // namespace phase_diagram
