#pragma once
// --resume FILE: the flags a checkpoint keeps of its run, and this command line merged with them.

#include "flags.hpp"
#include "program.hpp"
#include "settings.hpp"

#include "robust_flags.hpp"  // resume_refusal

#include <talus/io/checkpoint.hpp>

#include <set>
#include <string>
#include <vector>

namespace intruder_app {

/// Flags that may differ between a run and its --resume: they change neither the physics nor the outputs.
inline bool may_change_on_resume(const std::string& flag) {
    static const std::set<std::string> flags{"--resume",   "--threads",      "--quiet",
                                             "--no-plots", "--print-config", "--force"};
    return flags.count(flag) != 0;
}
inline bool is_path_flag(const std::string& flag) {
    return flag == "--bed" || flag == "--out" || flag == "--checkpoint" || flag == "--save-bed";
}
inline std::string absolute_text(const std::string& path) {
    return fs::absolute(fs::path(path)).lexically_normal().string();
}

/// The run's flags as a checkpoint keeps them (one token per line): everything but this command's
/// own (--resume, --threads, --quiet, --no-plots, --print-config), paths absolute, and --out always,
/// so that `--resume FILE` alone, from any folder, continues the same run (--force included).
inline std::string saved_arguments(const settings& s) {
    std::string text;
    const auto token = [&](const std::string& t) { text += t + "\n"; };
    for (const auto& [flag, values] : s.given) {
        if ((may_change_on_resume(flag) && flag != "--force") || flag == "--out") continue;
        token(flag);
        for (const auto& v : values) token(is_path_flag(flag) ? absolute_text(v) : v);
    }
    token("--out");
    token(absolute_text(s.out.string()));
    return text;
}

inline std::vector<std::string> split_lines(const std::string& text) {
    std::vector<std::string> out;
    std::size_t begin = 0;
    for (std::size_t end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1)
        out.push_back(text.substr(begin, end - begin));
    return out;
}

/// Whether this command line's values of a flag repeat the run's (paths compared absolute).
inline bool same_values(const std::string& flag, const std::vector<std::string>& a, const std::vector<std::string>& b) {
    if (!is_path_flag(flag)) return a == b;
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (absolute_text(a[k]) != absolute_text(b[k])) return false;
    return true;
}

/// Refuses a flag on this command line that the run was started without, or with another value.
inline void check_repeated_flags(const settings& now, const settings& original) {
    for (const auto& [flag, values] : now.given) {
        if (may_change_on_resume(flag)) continue;
        const auto it = original.given.find(flag);
        if (it != original.given.end() && same_values(flag, values, it->second)) continue;
        std::string was;
        if (it != original.given.end())
            for (const auto& v : it->second) was += " " + v;
        throw usage_error(
            flag, it == original.given.end()
                      ? "the interrupted run was started without it; --resume FILE continues the run as it was started "
                        "(only --threads, --quiet, --no-plots, --force may be given)"
                      : "the interrupted run was started with " + flag + was +
                            "; --resume FILE continues the run as it was started (drop " + flag + ")");
    }
}

/// With --resume FILE of a checkpoint that carries its run's flags: the run's settings, with the
/// flags that may change taken from this command line; any other flag given here must repeat the
/// run's value (a different one is refused, naming it). Without such a record (an older file): as given.
template <class Profile>
settings merge_with_checkpoint(settings now) {
    talus::io::checkpoint_extra extra;
    try {
        extra = talus::io::read_checkpoint_extra(*now.robust.resume);
    } catch (const talus::invalid_parameter& e) {
        throw intruder_robust::resume_refusal(*now.robust.resume, e);
    }
    if (!extra.contains("intruder.arguments")) return now;
    const std::string file = now.robust.resume->string();
    const std::string program =
        extra.contains("intruder.program") ? extra.get_string("intruder.program") : program_name();
    if (program != program_name())
        throw usage_error("--resume", file + ": a checkpoint of a '" + program + "' run: continue it with " + program +
                                          " --resume " + file);
    std::vector<std::string> args = split_lines(extra.get_string("intruder.arguments"));
    auto original = parse_arguments<Profile>(args);
    if (!original) throw usage_error("--resume", file + ": the stored flags ask for help");
    check_repeated_flags(now, *original);
    for (const auto& [flag, values] : now.given) {
        if (!may_change_on_resume(flag) || original->given.count(flag)) continue;  // --force: once
        args.push_back(flag);
        args.insert(args.end(), values.begin(), values.end());
    }
    auto merged = parse_arguments<Profile>(args);
    if (!merged) throw usage_error("--resume", file + ": the stored flags ask for help");
    return std::move(*merged);
}

}  // namespace intruder_app
