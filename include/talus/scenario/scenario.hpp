#pragma once
// The paper's experiment (Huang, Ran, Blumenfeld): the composed model, bed preparation, the
// oscillating-intruder run and its analysis, beds as LAMMPS data files. docs/scenario.md.

#include <talus/scenario/bed.hpp>
#include <talus/scenario/bed_file.hpp>
#include <talus/scenario/experiment.hpp>
#include <talus/scenario/model.hpp>
#include <talus/scenario/random.hpp>
#include <talus/scenario/wake.hpp>
