#pragma once
// The output directory (--out): made and locked before any work, its earlier run's outputs
// cleared, and given back when the input is refused.

#include "program.hpp"
#include "settings.hpp"

#include "../common/output_paths.hpp"  // output paths checked before any work
#include "../common/run_lock.hpp"      // one run per --out
#include "robust_flags.hpp"            // validate_paths

#include <talus/io/atomic_file.hpp>

#include <iostream>
#include <memory>
#include <string>

namespace intruder_app {

/// The output directory this process made or locked: a refused run (exit 2) takes them back.
struct output_claim {
    fs::path dir;
    bool created = false, locked = false;
};
inline output_claim& claimed_output() {
    static output_claim claim;
    return claim;
}
inline void release_claimed_output() {
    auto& c = claimed_output();
    std::error_code ec;
    if (c.locked) fs::remove(c.dir / ".run.lock", ec);
    if (c.created && fs::is_empty(c.dir, ec)) fs::remove(c.dir, ec);
    c = {};
}

/// Removes what an earlier run left under the names a new run writes (bed.data stays: it is the
/// bed cache, checked by key); says what it removed.
inline void clear_earlier_run(const settings& s) {
    std::error_code ec;
    std::string cleared;
    for (const char* name :
         {"trajectory.csv", "trajectory.csv.partial", "summary.json", "particles.dump", "particles.dump.partial",
          "particles.pvd", "vtk", "snapshots", "rise.png", "snapshots.png", "last_good.checkpoint", "last_good.vtp"}) {
        const fs::path path = s.out / name;
        if (!fs::exists(fs::symlink_status(path, ec))) continue;
        fs::remove_all(path, ec);
        if (ec) throw usage_error("--out", "cannot remove the earlier run's '" + path.string() + "': " + ec.message());
        cleared += std::string(cleared.empty() ? "" : ", ") + name + (fs::path(name).has_extension() ? "" : "/");
    }
    if (!cleared.empty() && !s.quiet)
        std::cerr << said("cleared the earlier run's outputs in ") << s.out.string() << ": " << cleared << "\n";
}

/// Makes --out (and takes its run lock), checks every output path, and clears what an earlier
/// run left there; before any work.
inline void prepare_outputs(settings& s) {
    std::error_code ec;
    claimed_output() = {s.out, !fs::exists(s.out, ec), false};
    talus_programs::prepare_output_directory("--out", s.out);
    std::string holder;
    auto lock = talus_programs::directory_lock::try_acquire(s.out, holder);
    if (!lock) throw usage_error("--out", talus_programs::locked_message(s.out, holder));
    s.lock = std::make_shared<talus_programs::directory_lock>(std::move(*lock));
    claimed_output().locked = true;
    if (s.save_bed) talus_programs::check_output_file("--save-bed", *s.save_bed);
    if (!s.robust.checkpoint) {
        s.robust.checkpoint = s.out / "run.checkpoint";
        s.robust.checkpoint_by_default = true;
    }
    intruder_robust::validate_paths(s.robust);
    // Writers killed earlier left hidden temporaries; the lock says no other process owns them.
    for (const fs::path& dir : {s.out, s.out / "vtk", s.out / "snapshots"}) talus::io::remove_stale_temporaries_in(dir);
    if (s.robust.resume || s.drive.duration == 0.0) return;
    if (s.robust.checkpoint_by_default && fs::exists(*s.robust.checkpoint, ec))
        throw usage_error("--out", "'" + s.out.string() + "' holds an interrupted run: continue it with " +
                                       program_name() + " --resume " + s.robust.checkpoint->string() +
                                       ", or delete that file to start over");
    clear_earlier_run(s);
}

}  // namespace intruder_app
