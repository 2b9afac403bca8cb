#pragma once
// The cavity model's numbers (theory_json) as the lines --theory and a finished sweep print.
#include <talus/io/number_format.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <ostream>
#include <string>

namespace phase_diagram {

/// The thresholds at each amplitude of `table`, one line each.
inline void print_by_amplitude(const nlohmann::json& j, std::ostream& out, const char* table, const char* key,
                               const char* unit) {
    using talus::io::format_number;
    for (const auto& row : j[table]) {
        out << "    at A = " << format_number(row["A"].get<double>()) << " m/s (" << row["runs"].get<std::size_t>()
            << " runs): ";
        if (row[key].is_number())
            out << key << " = " << format_number(row[key].get<double>()) << " +- "
                << format_number(row["uncertainty"].get<double>()) << " " << unit << " ("
                << row["misclassified_runs"].get<int>() << " on the wrong side)\n";
        else out << "no " << key << " (" << row["note"].get<std::string>() << ")\n";
    }
}

inline void print_theory(const nlohmann::json& j, std::ostream& out) {
    auto num = [&](const char* key) {
        return j.contains(key) && j[key].is_number() ? talus::io::format_number(j[key].get<double>())
                                                     : std::string("-");
    };
    out << "cavity model (seed paper, section IV) for D = " << num("D") << " m, g = " << num("g")
        << " m/s^2, M = " << num("M") << " kg, alpha = " << num("alpha") << ", epsilon = " << num("epsilon")
        << ", phi = " << num("phi") << " N\n";
    out << "  f_c   = (alpha/2) sqrt(g/(2D))  = " << num("f_c") << " Hz   (no rise above)\n";
    out << "  A_min = sqrt(g D / 2)           = " << num("A_min") << " m/s  (no rise below)\n";
    out << "  g_c   = 2 phi / (epsilon M)     = " << num("g_c_from_phi_epsilon")
        << " m/s^2 (no sinking below A omega = g_c)\n";
    if (!j.contains("runs_with_a_rate")) return;
    out << "  from " << j["runs_with_a_rate"].get<std::size_t>() << " runs: ";
    if (j["g_c_from_sweep"].is_number())
        out << "g_c = " << num("g_c_from_sweep") << " +- " << num("g_c_from_sweep_uncertainty") << " m/s^2 ("
            << j["g_c_misclassified_runs"].get<int>()
            << " runs on the wrong side), phi = epsilon M g_c / 2 = " << num("phi_from_sweep_g_c") << " N\n";
    else out << "no g_c: " << j["g_c_from_sweep_note"].get<std::string>() << "\n";
    out << "  sinking boundary at each amplitude:\n";
    print_by_amplitude(j, out, "g_c_by_amplitude", "g_c", "m/s^2");
    out << "  rising stops above, at each amplitude (cavity model: f_c for every A):\n";
    print_by_amplitude(j, out, "rise_frequency_by_amplitude", "f_rise", "Hz");
}

}  // namespace phase_diagram
