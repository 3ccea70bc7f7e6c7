// Feasible starting points for a limited search (SPEC §5 "Limits"): a candidate that breaks an
// actuator limit on some tuning scenario is slowed down until its peaks fit. Every peak the
// limits bound falls with a slower reference: the acceleration torques with 1/S², the link
// speed with the ramp speed, the spring torque with both. So the candidate is stretched along
// a ladder — ramp S × kStretch^k, ramp speed × kSlowdown^k, and the period lengthened by what the
// ramp gained, so that each update still comes after its move — and the first rung whose every
// case (scenario × plant) stays within the limits is the start. The rungs are simulated in one parallel batch.
#pragma once

#include <optional>
#include <vector>

#include "tuner/scenario_run.hpp"
#include "tuner/search_space.hpp"
#include "tuner/case_runner.hpp"
#include "tuner/tuning_cases.hpp"

namespace ejtune {

struct StretchedStart {
  Candidate candidate;   ///< the least stretched rung within the limits (or the one closest to them)
  int rung = 0;          ///< 0: the candidate as given was already within them
  bool within = false;   ///< that rung's peaks fit on every scenario
  double excess = 0.0;   ///< its largest peak/limit − 1 (≤ 0 when within)
};

/// Stretches `candidate` (see the header) within `bounds`; `run` holds the limits and the
/// integrator settings. Each rung runs for two of its iterations past its longest first move
/// (capped by run.max_horizon): the peaks of a move come in its own iteration.
StretchedStart stretchToLimits(const TuningCases& cases, const Candidate& candidate, const SearchBounds& bounds, const RunSettings& run,
                               const CaseRunner& runner);

}  // namespace ejtune
