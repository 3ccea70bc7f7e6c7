// The search's CPU-time guard, as `tune --time-budget` and Python's `time_budget=` set it: stage 2's
// guard, and stage 1's Ipopt guard in the same proportion as the defaults (3 s to 56 s), so that a
// slower machine or build given a larger budget stops on the evaluation and iteration limits, and
// finds the same gains as a fast one with the default.
#pragma once

#include "tuner/tuner.hpp"

namespace ejtune {

inline void setTimeBudget(TuneOptions& options, double cpu_seconds) {
  const TuneOptions defaults;
  options.stage2_cpu_seconds = cpu_seconds;
  options.stage1_seconds = defaults.stage1_seconds * cpu_seconds / defaults.stage2_cpu_seconds;
}

}  // namespace ejtune
