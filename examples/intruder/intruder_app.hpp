#pragma once
// The `intruder` program (and `drag`, the same program for a dragged intruder). The physics is the
// library's (talus/intruder); main.cpp names the simulation type, whose intruder motion decides the
// drive's flags (motion_flags.hpp). One header each:
//   app.hpp           intruder_app::run<Simulation>: the steps below, and failures as one line
//   flags.hpp         the command line; presets.hpp, motion_flags.hpp: what a preset and a motion fill in
//   settings.hpp      the resolved parameters, --print-config
//   resume.hpp        --resume: the run's own flags from its checkpoint
//   output_dir.hpp    --out: made, locked, cleared
//   bed_source.hpp    the bed: loaded, reused or prepared
//   summary.hpp       summary.json
//   figures.hpp       the figure step (rise.png, snapshots.png through the plotting script)
//   robust_flags.hpp  the checkpoint, resume, VTK and dump flags
//   run_outputs.hpp   the time-step check, the fingerprint, the trajectory and snapshots
//   robust_run.hpp    the run: checkpoints, VTK/dump, blow-up handling
// Flags and outputs: docs/intruder.md.

#include "app.hpp"
