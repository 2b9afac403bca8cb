#pragma once
// The paper's experiment (Huang, Ran, Blumenfeld), a module of its own over the framework
// (<talus/talus.hpp>): the composed system and the paper's constants, bed preparation, the
// oscillating (or dragged) intruder's run and its analysis, the wake, the cavity model, beds as
// LAMMPS data files. CMake target talus::intruder. docs/intruder.md.

#include <talus/intruder/analysis.hpp>
#include <talus/intruder/bed.hpp>
#include <talus/intruder/bed_file.hpp>
#include <talus/intruder/bed_metrics.hpp>
#include <talus/intruder/bed_spec.hpp>
#include <talus/intruder/cavity.hpp>
#include <talus/intruder/experiment.hpp>
#include <talus/intruder/motion.hpp>
#include <talus/intruder/random.hpp>
#include <talus/intruder/settle.hpp>
#include <talus/intruder/system.hpp>
#include <talus/intruder/wake.hpp>
