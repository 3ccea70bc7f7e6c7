// The search's time guards, as `tune --time-budget` and Python's `time_budget=` set them: stage 2's
// CPU-time guard is the budget; stage 1's Ipopt guard and stage 2's wall-time guard follow in the
// defaults' proportions (6 s and 288 s to 90 s), so that a slower machine or build given a larger
// budget stops on the evaluation, work and iteration limits, and finds the same gains as a fast one
// with the default (under ASan, with other jobs on the cores, stage 2 passed 180 s of wall time).
// The work budget (TuneOptions::stage2_work) is not a time: it is the same on every machine.
#pragma once

#include "tuner/tuner.hpp"

namespace ejtune {

inline void setTimeBudget(TuneOptions& options, double cpu_seconds) {
  const TuneOptions defaults;
  options.stage2_cpu_seconds = cpu_seconds;
  options.stage1_seconds = defaults.stage1_seconds * cpu_seconds / defaults.stage2_cpu_seconds;
  options.stage2_wall_seconds = defaults.stage2_wall_seconds * cpu_seconds / defaults.stage2_cpu_seconds;
}

}  // namespace ejtune
