#pragma once
// The rise analysis as summary.json keys: one spelling for every program's summary.
#include <talus/intruder/experiment.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace talus_programs {

/// `a`'s status, rates and extremes into `summary` (a surface time that never came is null).
inline void add_analysis(nlohmann::json& summary, const talus::intruder::rise_analysis& a) {
    summary["status"] = std::string(talus::intruder::to_string(a.status));
    summary["initial_rise_rate"] = a.initial_rise_rate;
    summary["initial_rise_rate_fit"] = a.initial_rise_rate_fit;
    summary["final_rise"] = a.final_rise;
    summary["final_rate"] = a.final_rate;
    summary["max_rise"] = a.max_rise;
    summary["min_rise"] = a.min_rise;
    summary["surface_time"] = std::isnan(a.surface_time) ? nlohmann::json(nullptr) : nlohmann::json(a.surface_time);
}

}  // namespace talus_programs
