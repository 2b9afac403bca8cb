#pragma once
// The programs' command-line parsing: every refusal is one line, "<program>: <message>", exit 2.
#include <talus/core/error.hpp>
#include <talus/version.hpp>

#include "parameter_flags.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace talus_programs {

/// --version: "<program> (talus MAJOR.MINOR.PATCH)" on stdout, exit 0.
inline void add_version_flag(CLI::App& app, const std::string& program) {
    app.set_version_flag("--version", program + " (talus " + std::string(talus::version_string) + ")",
                         "print the program's and the library's version and exit");
}

/// CLI11's message with its line breaks turned into spaces (some of its messages span lines).
inline std::string one_line(std::string message) {
    for (auto& c : message)
        if (c == '\n') c = ' ';
    return message;
}

/// A library parameter spelled as a flag: "initial window" -> "--initial-window" ("--dt" stays).
inline std::string flag_spelling(std::string parameter) {
    if (parameter.rfind("--", 0) == 0) return parameter;
    for (auto& c : parameter)
        if (c == ' ' || c == '_') c = '-';
    return "--" + parameter;
}

/// The library's refusal ("initial window: must be ...") with its parameter spelled as `app`'s
/// flag (parameter_flags.hpp's table) when the app has that flag; otherwise as written (a bed
/// file's line, say, or the program's own check, which names its flag).
inline std::string with_flag(const CLI::App& app, const talus::invalid_parameter& e) {
    return with_flag(e, [&](const std::string& flag) { return app.get_option_no_throw(flag) != nullptr; });
}

/// A check for options that must be positive and finite, with a message that says so (CLI11's
/// PositiveNumber prints the whole double range).
inline const CLI::Validator positive_number(
    [](std::string& text) -> std::string {
        try {
            std::size_t used = 0;
            const double v = std::stod(text, &used);
            if (used == text.size() && v > 0.0 && v <= 1.7976931348623157e308) return {};
        } catch (const std::exception&) {
        }
        return "must be a positive number, got '" + text + "'";
    },
    "POSITIVE");

/// The integrators a program offers with --integrator (it instantiates one simulation type per
/// name), and the step each runs at without --dt.
inline constexpr const char* integrator_help =
    "gear (6-value Gear, the paper's; the default) or verlet-implicit (position Verlet with the tangential force "
    "implicit, docs/model.md \"Implicit friction\"; without --dt it runs at 2e-5 s for drive speeds up to 1 m/s, "
    "1.75e-5 s up to 2 m/s, 1e-5 s above)";
inline const std::vector<std::string> integrator_names{"gear", "verlet-implicit"};
/// The step verlet-implicit runs at without --dt, from the fastest drive speed (the largest
/// expected impact speed): 2e-5 s up to 1 m/s, 1.75e-5 s up to 2 m/s, 1e-5 s above. Each resolves
/// the shortest contact with at least the 50 steps the time-step check asks for, and at each the
/// frictional collisions match Gear's converged ones (docs/model.md, "Implicit friction").
inline double implicit_friction_dt(double fastest_drive_speed) {
    const double v = std::abs(fastest_drive_speed);
    return v <= 1.0 ? 2e-5 : v <= 2.0 ? 1.75e-5 : 1e-5;
}

/// The value of `flag` on the command line before the full parse (which checks it), from its last
/// "--flag value" or "--flag=value"; none when absent.
inline std::optional<std::string> flag_value(int argc, char** argv, const std::string& flag) {
    std::optional<std::string> value;
    for (int k = 1; k < argc; ++k) {
        const std::string arg = argv[k];
        if (arg == flag && k + 1 < argc) value = argv[k + 1];
        else if (arg.rfind(flag + "=", 0) == 0) value = arg.substr(flag.size() + 1);
    }
    return value;
}

/// The value of --integrator before the full parse: the program picks the simulation type with
/// it. "gear" when absent or misspelt.
inline std::string integrator_flag(int argc, char** argv) {
    const std::string name = flag_value(argc, argv, "--integrator").value_or("gear");
    return name == "verlet-implicit" ? name : "gear";
}

/// app.parse(argc, argv). Returns the exit code when the program should stop: 0 after --help
/// (printed), 2 after a parse error (printed as "<program>: <message>"); std::nullopt to go on.
inline std::optional<int> parse_or_exit_code(CLI::App& app, int argc, char** argv, const std::string& program) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e);  // --version and the like
        std::cerr << program << ": " << one_line(e.what()) << "\n";
        return 2;
    }
    return std::nullopt;
}

}  // namespace talus_programs
