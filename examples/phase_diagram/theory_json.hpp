#pragma once
// The cavity model's numbers as JSON, with g_c and the rise frequencies estimated from a results.csv.
#include "settings.hpp"
#include "usage_error.hpp"

#include <talus/intruder/cavity.hpp>
#include <talus/io/atomic_file.hpp>
#include <talus/io/csv.hpp>
#include <talus/io/number_format.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace phase_diagram {

/// A line of a CSV file split at its commas.
inline std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream in(line);
    std::string field;
    while (std::getline(in, field, ',')) fields.push_back(field);
    return fields;
}

/// Reads (A, f, initial rise rate) of every run that has a rate from a results.csv.
inline std::vector<intruder::sweep_sample> read_sweep_samples(const fs::path& results) {
    std::ifstream in(results);
    if (!in) throw usage_error("--theory-results: cannot read '" + results.string() + "'");
    std::string line;
    std::getline(in, line);
    const std::vector<std::string> header = csv_fields(line);
    auto column = [&](const std::string& name) {
        for (std::size_t k = 0; k < header.size(); ++k)
            if (header[k] == name) return k;
        throw usage_error("--theory-results: '" + results.string() + "' has no column " + name);
    };
    const std::size_t c_amp = column("amplitude"), c_freq = column("frequency"), c_rate = column("initial_rise_rate");
    const std::size_t needed = std::max({c_amp, c_freq, c_rate});
    std::vector<intruder::sweep_sample> samples;
    while (std::getline(in, line)) {
        const std::vector<std::string> fields = csv_fields(line);
        double a = 0, freq = 0, rate = 0;
        if (fields.size() > needed && talus::io::parse_number(fields[c_amp], a) &&
            talus::io::parse_number(fields[c_freq], freq) && talus::io::parse_number(fields[c_rate], rate) &&
            std::isfinite(a) && std::isfinite(freq) && std::isfinite(rate))
            samples.push_back({a, freq, rate});
    }
    return samples;
}

/// One row per amplitude: its threshold under `key` with its uncertainty, or null and why.
inline nlohmann::json by_amplitude_rows(const std::vector<intruder::amplitude_threshold>& estimates, const char* key) {
    auto rows = nlohmann::json::array();
    for (const auto& t : estimates) {
        nlohmann::json row{{"A", t.amplitude}, {"runs", t.runs}};
        if (t.estimate) {
            row[key] = t.estimate->value;
            row["uncertainty"] = t.estimate->uncertainty;
            row["misclassified_runs"] = t.estimate->misclassified;
        } else {
            row[key] = nullptr;
            row["note"] = t.note;
        }
        rows.push_back(std::move(row));
    }
    return rows;
}

/// g_c pooled over all runs, and g_c and the rise frequency at each amplitude, into `j`.
inline void add_sweep_estimates(nlohmann::json& j, const settings& s,
                                const std::vector<intruder::sweep_sample>& samples) {
    const auto& p = s.cavity;
    j["runs_with_a_rate"] = samples.size();
    j["sink_tolerance"] = s.sink_tolerance;
    j["rise_tolerance"] = s.rise_tolerance;
    std::vector<intruder::rise_sample> pooled;
    for (const auto& r : samples) pooled.push_back({r.acceleration(), r.rise_rate});
    try {
        const auto est = intruder::estimate_critical_acceleration(pooled, s.sink_tolerance);
        j["g_c_from_sweep"] = est.value;
        j["g_c_from_sweep_uncertainty"] = est.uncertainty;
        j["g_c_misclassified_runs"] = est.misclassified;
        j["phi_from_sweep_g_c"] = intruder::mobilising_force_from(est.value, p);
    } catch (const talus::invalid_parameter& e) {
        j["g_c_from_sweep"] = nullptr;
        j["g_c_from_sweep_note"] = e.what();
    }
    j["g_c_by_amplitude"] =
        by_amplitude_rows(intruder::estimate_critical_acceleration_by_amplitude(samples, s.sink_tolerance), "g_c");
    j["rise_frequency_by_amplitude"] =
        by_amplitude_rows(intruder::estimate_rise_frequency_by_amplitude(samples, s.rise_tolerance), "f_rise");
}

/// The model's f_c, A_min and g_c for --theory-*; with `samples`, the sweep's estimates too.
inline nlohmann::json theory_json(const settings& s, const std::vector<intruder::sweep_sample>* samples) {
    const auto& p = s.cavity;
    nlohmann::json j{{"D", p.intruder_diameter},
                     {"g", p.gravity},
                     {"M", p.intruder_mass},
                     {"alpha", p.alpha},
                     {"epsilon", p.epsilon},
                     {"phi", p.mobilising_force},
                     {"f_c", intruder::critical_frequency(p)},
                     {"A_min", intruder::minimal_amplitude(p)},
                     {"g_c_from_phi_epsilon", intruder::critical_acceleration(p)}};
    if (samples) add_sweep_estimates(j, s, *samples);
    return j;
}

inline void write_theory_file(const fs::path& dir, const nlohmann::json& j) {
    talus::io::write_file_atomically(dir / "theory.json", j.dump(2) + "\n");
}

/// DIR/theory.json: the cavity model for the paper's D, g and the intruder's actual mass, with
/// g_c estimated from DIR/results.csv.
inline nlohmann::json write_sweep_theory(const settings& s, const intruder::bed& bed) {
    settings t = s;
    t.cavity.intruder_diameter = 2.0 * bed.particles.radius[bed.intruder];
    t.cavity.gravity = s.physics.gravity;
    t.cavity.intruder_mass = bed.particles.mass[bed.intruder] * (s.resettle ? 1.0 : s.mass_factor);
    const auto samples = read_sweep_samples(s.out / "results.csv");
    auto j = theory_json(t, &samples);
    write_theory_file(s.out, j);
    return j;
}

}  // namespace phase_diagram
