#pragma once
// Tests of the paper's module include it through this header: the framework as talus_include.hpp
// gives it (tree or amalgamation), then <talus/intruder.hpp> from the same place.
#include "talus_include.hpp"

#include <talus/intruder.hpp>
