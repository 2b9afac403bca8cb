#pragma once
// A run's summary.json read back: whether the run is finished under its key, and its numbers as text.
#include <talus/io/number_format.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace phase_diagram {

/// A summary.json, if it exists and parses.
inline std::optional<nlohmann::json> read_summary(const std::filesystem::path& summary) {
    std::ifstream in(summary);
    if (!in) return std::nullopt;
    try {
        return nlohmann::json::parse(in);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

/// The summary when it is of this key (and, with `retry_failed`, not a failed run).
inline std::optional<nlohmann::json> finished_run(const std::filesystem::path& summary, const std::string& key,
                                                  bool retry_failed = false) {
    auto j = read_summary(summary);
    // A failed run is redone by the next invocation (after a fix it may succeed).
    if (j && j->value("key", std::string()) == key && (!retry_failed || j->value("status", std::string()) != "failed"))
        return j;
    return std::nullopt;
}

/// The summary of a run finished under another key (other settings: it is run again), if there is one.
inline std::optional<nlohmann::json> finished_under_other_key(const std::filesystem::path& summary,
                                                              const std::string& key) {
    auto j = read_summary(summary);
    if (j && j->value("key", key) != key && j->value("status", std::string("failed")) != "failed") return j;
    return std::nullopt;
}

/// A summary's number as the CSV files write it: "nan" when absent or not a number.
inline std::string json_number(const nlohmann::json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_number()) return "nan";
    if (j[key].is_number_integer()) return std::to_string(j[key].get<std::int64_t>());
    return talus::io::format_number(j[key].get<double>());
}

}  // namespace phase_diagram
