#pragma once
// What the command line knows of the intruder's motion: `motion_flags<Profile>` adds the motion's
// own flags, names its presets and help texts, and prints and records its fields. The simulation
// type's profile picks one at compile time (talus::intruder::intruder_motion does the physics).

#include "presets.hpp"

#include <talus/drive/drivers.hpp>
#include <talus/intruder.hpp>
#include <talus/io/number_format.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <map>
#include <ostream>
#include <string>

namespace intruder_app {

/// Specialised for each profile the program drives; see the two below.
template <class Profile>
struct motion_flags;

/// Whether a profile has its motion_flags (the program drives only those).
template <class Profile>
concept has_motion_flags = requires { motion_flags<Profile>::description; };

inline bool given(const CLI::Option* o) {
    return o && o->count() > 0;
}

/// The paper's oscillation, v_x = A sin(2 pi f t): --amplitude, --frequency.
template <>
struct motion_flags<talus::drive::sinusoid> {
    static constexpr const char* description =
        "Oscillating intruder in a 2D granular bed (Huang, Ran, Blumenfeld): prepares or loads a settled "
        "bed, drives the intruder at v_x = A sin(2 pi f t), and writes trajectory.csv, summary.json and "
        "PNG pictures to --out.";
    static constexpr const char* preset_help = "demo (reduced bed, default) or paper (20,000 discs, 10 s)";
    static constexpr const char* duration_help =
        "simulated time [s] (demo 1, paper 10); 0 prepares (and with --save-bed saves) the bed only";
    static constexpr const char* intruder_x_help =
        "intruder centre from the left wall, in d (demo: 8.63, centring its stroke; otherwise the middle)";
    static const std::map<std::string, preset>& presets() { return oscillation_presets(); }

    struct values {
        double amplitude = 0, frequency = 0;
        CLI::Option *amplitude_option = nullptr, *frequency_option = nullptr;
    };
    static void add(CLI::App& app, values& v) {
        v.amplitude_option = app.add_option("--amplitude", v.amplitude, "A: velocity amplitude [m/s] (preset: 1)");
        v.frequency_option = app.add_option("--frequency", v.frequency, "f: drive frequency [Hz] (preset: 2.5)");
    }
    /// The given flags over the preset's values.
    static void resolve(const values& v, talus::intruder::run_settings& drive) {
        if (given(v.amplitude_option)) drive.amplitude = v.amplitude;
        if (given(v.frequency_option)) drive.frequency = v.frequency;
    }
    static void print(std::ostream& o, const talus::intruder::run_settings& drive) {
        o << "amplitude=" << talus::io::format_number(drive.amplitude) << "\n"
          << "frequency=" << talus::io::format_number(drive.frequency) << "\n";
    }
    static nlohmann::json json(const talus::intruder::run_settings& drive) {
        return {{"motion", "oscillating"}, {"amplitude", drive.amplitude}, {"frequency", drive.frequency}};
    }
};

/// A one-way drag at v after a half-cosine ramp: --speed, --ramp-time.
template <>
struct motion_flags<talus::drive::constant_velocity> {
    static constexpr const char* description =
        "Intruder dragged through a 2D granular bed: prepares or loads a settled bed (as the intruder "
        "program does), drags the intruder one way at v_x = v after a half-cosine ramp, and writes "
        "trajectory.csv, summary.json and PNG pictures to --out.";
    static constexpr const char* preset_help = "demo (reduced bed, default) or paper (20,000 discs, 1.5 s)";
    static constexpr const char* duration_help =
        "simulated time [s] (demo 1, paper 1.5); 0 prepares (and with --save-bed saves) the bed only";
    static constexpr const char* intruder_x_help =
        "intruder centre from the left wall, in d (presets: demo 5.25, paper 63.1, centring the path; otherwise the middle)";
    static const std::map<std::string, preset>& presets() { return drag_presets(); }

    struct values {
        double speed = 0, ramp_time = 0;
        CLI::Option *speed_option = nullptr, *ramp_time_option = nullptr;
    };
    static void add(CLI::App& app, values& v) {
        v.speed_option = app.add_option("--speed", v.speed,
                                        "v: drag velocity [m/s], negative towards the left wall (demo 0.2, paper 0.5)");
        v.ramp_time_option = app.add_option(
            "--ramp-time", v.ramp_time, "time to reach v through a half-cosine ramp [s] (preset: 0.05; 0: at once)");
    }
    static void resolve(const values& v, talus::intruder::run_settings& drive) {
        if (given(v.speed_option)) drive.speed = v.speed;
        if (given(v.ramp_time_option)) drive.ramp_time = v.ramp_time;
    }
    static void print(std::ostream& o, const talus::intruder::run_settings& drive) {
        o << "speed=" << talus::io::format_number(drive.speed) << "\n"
          << "ramp_time=" << talus::io::format_number(drive.ramp_time) << "\n";
    }
    static nlohmann::json json(const talus::intruder::run_settings& drive) {
        return {{"motion", "drag"}, {"speed", drive.speed}, {"ramp_time", drive.ramp_time}};
    }
};

}  // namespace intruder_app
