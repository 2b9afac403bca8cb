#pragma once
// results.csv, timings.csv and ensemble.csv assembled from the runs' summaries.
#include "run_summary.hpp"
#include "settings.hpp"
#include "sweep_plan.hpp"

#include <talus/io/atomic_file.hpp>
#include <talus/io/number_format.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace phase_diagram {

/// The columns of results.csv (deterministic: no wall times; those are in timings.csv).
inline const std::vector<std::string>& result_columns() {
    static const std::vector<std::string> c{"amplitude",     "frequency",   "seed",      "initial_rise_rate",
                                            "final_rise",    "status",      "A_omega",   "initial_rise_rate_fit",
                                            "final_rate",    "max_rise",    "min_rise",  "surface_time",
                                            "initial_depth", "final_depth", "particles", "dt",
                                            "duration",      "steps",       "run"};
    return c;
}

inline std::string result_row(const run_point& pt, const nlohmann::json& j) {
    std::ostringstream row;
    row << format_number(pt.amplitude) << ',' << format_number(pt.frequency) << ',' << pt.seed << ','
        << json_number(j, "initial_rise_rate") << ',' << json_number(j, "final_rise") << ','
        << j.value("status", std::string("unknown"));
    for (const char* c : {"A_omega", "initial_rise_rate_fit", "final_rate", "max_rise", "min_rise", "surface_time",
                          "initial_depth", "final_depth", "particles", "dt", "duration", "steps"})
        row << ',' << json_number(j, c);
    row << ',' << pt.id << "\n";
    return row.str();
}

inline std::string timing_row(const run_point& pt, const nlohmann::json& j) {
    return pt.id + ',' + json_number(j, "wall_time") + ',' + json_number(j, "steps") + ',' +
           json_number(j, "particle_steps_per_s") + "\n";
}

/// The mean and the sample standard deviation (0 for one value, NaN for none).
inline std::pair<double, double> mean_and_std(const std::vector<double>& v) {
    if (v.empty()) return {NAN, NAN};
    double m = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    double q = 0;
    for (double x : v) q += (x - m) * (x - m);
    return {m, v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0};
}

/// The seeds of one (A, f) that have a rate, to be written as one row of ensemble.csv.
struct ensemble_member_values {
    std::vector<double> rates, rises;

    /// Non-const: a missing rate reads as null (and is refused) as in any summary.
    void add(nlohmann::json& j) {
        const std::string st = j.value("status", std::string());
        if (st == "stroke_too_wide" || st == "failed" || st == "pending") return;
        rates.push_back(j["initial_rise_rate"].get<double>());
        rises.push_back(j["final_rise"].get<double>());
    }
    /// Its row, after which it starts over for the next (A, f).
    std::string take_row(const run_point& pt) {
        const auto [rm, rs] = mean_and_std(rates);
        const auto [fm, fsd] = mean_and_std(rises);
        std::ostringstream row;
        row << format_number(pt.amplitude) << ',' << format_number(pt.frequency) << ',' << format_number(a_omega(pt))
            << ',' << rates.size() << ',' << format_number(rm) << ',' << format_number(rs) << ',' << format_number(fm)
            << ',' << format_number(fsd) << "\n";
        rates.clear(), rises.clear();
        return row.str();
    }
};

/// results.csv, timings.csv and ensemble.csv (mean and sample standard deviation over seeds).
/// `allow_pending`: a run without a finished summary gets a row with status `pending`, the step and
/// duration it is to run at (what a plan of the sweep's cost needs), and NaNs.
/// Returns the number of pending runs.
inline std::size_t assemble(const settings& s, const std::vector<run_point>& points,
                            const std::vector<std::string>& keys, bool allow_pending = false) {
    std::string results, timings = "run,wall_time,steps,particle_steps_per_s\n",
                         ensemble =
                             "amplitude,frequency,A_omega,runs,initial_rise_rate_mean,initial_rise_rate_std,"
                             "final_rise_mean,final_rise_std\n";
    for (const auto& c : result_columns()) results += (results.empty() ? "" : ",") + c;
    results += "\n";
    ensemble_member_values members;
    std::size_t pending = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
        auto j = finished_run(s.out / "runs" / points[i].id / "summary.json", keys[i]);
        if (!j && allow_pending) {
            ++pending;
            j = nlohmann::json{{"status", "pending"},
                               {"A_omega", a_omega(points[i])},
                               {"dt", points[i].dt},
                               {"duration", s.drive.duration}};
        }
        if (!j) throw std::runtime_error("run " + points[i].id + " has no finished summary.json");
        results += result_row(points[i], *j);
        timings += timing_row(points[i], *j);
        members.add(*j);
        if (points[i].seed == s.seeds - 1) ensemble += members.take_row(points[i]);  // last seed of this (A, f)
    }
    talus::io::write_file_atomically(s.out / "results.csv", results);
    talus::io::write_file_atomically(s.out / "timings.csv", timings);
    talus::io::write_file_atomically(s.out / "ensemble.csv", ensemble);
    return pending;
}

}  // namespace phase_diagram
