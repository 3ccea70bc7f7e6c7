// α by optimization (SPEC §3 "optimization"): a global NLopt stage (DIRECT-L, deterministic) over
// the domain box, then local polishes (L-BFGS with the analytic gradient, then BOBYQA, which does
// not need the gradient where the largest |eigenvalue| is not simple) from the best samples and
// the global stage's best point. Every value it reports was evaluated: a lower bound on α.
#pragma once

#include <string>
#include <vector>

#include "analysis/alpha_objective.hpp"
#include "analysis/alpha_sampling.hpp"

namespace ejtune {

struct OptimizationOutcome {
  AlphaPoint best;
  AlphaPoint global;     ///< DIRECT-L's best point
  int polishes = 0;      ///< local searches run
  long evaluations = 0;  ///< f evaluations (gradients count as their Hessians)
  double seconds = 0.0;
};

/// Global stage with `global_evaluations` evaluations (none when 0), then a polish from each start.
OptimizationOutcome optimizeAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                                  const std::vector<AlphaPoint>& starts, long global_evaluations);

/// One local polish from q0 inside the domain: L-BFGS, then BOBYQA from where it stopped.
/// Returns the best point evaluated (never worse than q0).
AlphaPoint polishAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                       const Eigen::VectorXd& q0);

}  // namespace ejtune
