#pragma once
// The programs' command-line parsing: every refusal is one line, "<program>: <message>", exit 2.
#include <talus/core/error.hpp>

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <optional>
#include <string>

namespace talus_programs {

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
/// flag when the app has that flag; otherwise as the library wrote it (a bed file's line, say).
inline std::string with_flag(const CLI::App& app, const talus::invalid_parameter& e) {
    const std::string flag = flag_spelling(e.parameter());
    if (app.get_option_no_throw(flag) == nullptr) return e.what();
    return flag + std::string(e.what()).substr(e.parameter().size());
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
