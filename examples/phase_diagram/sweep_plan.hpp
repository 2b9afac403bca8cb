#pragma once
// The sweep's runs: one per (A, f, seed), each with its directory name, its bed and its key.
#include "beds.hpp"
#include "bodies.hpp"
#include "file_texts.hpp"
#include "settings.hpp"

#include <talus/io/number_format.hpp>

#include <cstddef>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace phase_diagram {

using talus::io::format_number;

struct run_point {
    double amplitude, frequency;
    int seed;
    std::string id;  ///< directory name under runs/
    double dt;       ///< the run's step [s] (step_of)
};

/// The drive's acceleration amplitude A omega.
inline double a_omega(const run_point& pt) {
    return pt.amplitude * 2.0 * std::numbers::pi * pt.frequency;
}

/// A number in a directory name: '-' spelled 'm'.
inline std::string number_tag(double v) {
    std::string t = format_number(v);
    for (auto& c : t)
        if (c == '-') c = 'm';
    return t;
}

inline std::vector<run_point> make_points(const settings& s) {
    std::vector<run_point> points;
    for (double a : s.amplitudes)
        for (double f : s.frequencies)
            for (int k = 0; k < s.seeds; ++k) {
                std::string id = "A";  // appended piecewise: g++ 12 warns (-Wrestrict) on "A" + string&&
                id.append(number_tag(a)).append("_f").append(number_tag(f)).append("_s").append(std::to_string(k));
                points.push_back({a, f, k, id, step_of(s, a)});
            }
    return points;
}

/// Everything that determines a run's result except (A, f) (its step is in): a finished run with
/// another key is redone.
inline std::string run_key(const settings& s, const std::string& bed_fingerprint, const run_point& pt) {
    std::ostringstream o;
    o << "v1 bed=" << bed_fingerprint << " seed=" << pt.seed << " ensemble=" << s.ensemble;
    if (s.integrator != "gear") o << " integrator=" << s.integrator;  // gear's keys are those of earlier sweeps
    if (s.contact != "paper") o << " contact=" << s.contact << " eta=" << format_number(s.physics.dashpot_damping);
    if (s.resettle) o << " resettled";  // the bed's fingerprint holds the masses
    if (s.disc_masses) o << " disc_masses";
    if (s.lock_rotation) o << " lock_rotation";
    if (s.drive.centred_strokes) o << " centred_strokes";
    for (double v : {s.kick, s.mass_factor, s.drive.duration, pt.dt, s.drive.sample_every, s.drive.initial_window,
                     s.drive.settled_rate, s.drive.wall_margin, s.physics.young_modulus, s.physics.poisson_ratio,
                     s.physics.damping_time, s.physics.tangential_damping, s.physics.friction_bed,
                     s.physics.friction_intruder, s.physics.friction_wall, s.physics.gravity})
        o << ' ' << format_number(v);
    return fingerprint(o.str());
}

/// The runs, their keys (run i has keys[i]) and the loaded beds.
struct sweep_plan {
    std::vector<run_point> points;
    std::vector<std::string> keys;
    std::vector<intruder::bed> beds;
    bool one_bed_per_seed = false;

    std::size_t bed_index(int seed) const { return one_bed_per_seed ? static_cast<std::size_t>(seed) : std::size_t{0}; }
    const intruder::bed& bed_of(const run_point& pt) const { return beds[bed_index(pt.seed)]; }
};

/// The plan of the beds on disk (after prepare_beds).
inline sweep_plan make_plan(const settings& s) {
    sweep_plan plan{make_points(s), {}, {}, s.ensemble == "beds"};
    std::vector<std::string> bed_prints;
    for (int k = 0; k < bed_count(s); ++k) {
        const fs::path path = bed_path(s, k);
        plan.beds.push_back(load_given_bed(path));
        bed_prints.push_back(fingerprint(file_text(path)));
    }
    for (const auto& pt : plan.points) plan.keys.push_back(run_key(s, bed_prints[plan.bed_index(pt.seed)], pt));
    return plan;
}

}  // namespace phase_diagram
