// CheckOptions::problem: the rules the command line's check flags are checked by.
#include <cmath>

#include "analysis/check.hpp"

namespace ejtune {

std::optional<OptionProblem> CheckOptions::problem() const {
  const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (alpha && !positive(*alpha)) return OptionProblem{"alpha", "alpha", "must be a positive finite number"};
  if (conditions.gamma && !std::isfinite(*conditions.gamma))
    return OptionProblem{"conditions.gamma", "gamma", "must be a finite number"};
  if (!positive(static_map.tolerance))
    return OptionProblem{"static_map.tolerance", "tol", "must be a positive finite number"};
  if (static_map.max_iterations < 1)
    return OptionProblem{"static_map.max_iterations", "iterations", "must be a whole number ≥ 1"};
  if (static_map.max_iterations > kMaxStaticIterations)
    return OptionProblem{"static_map.max_iterations", "iterations",
                         "at most " + std::to_string(kMaxStaticIterations) +
                             " (each iteration is kept and listed; a sequence that has not met its tolerance by "
                             "then will not)"};
  if (!(conditions.reduction > 0.0 && conditions.reduction < 1.0))
    return OptionProblem{"conditions.reduction", "reduction", "must be between 0 and 1"};
  if (global.samples < 1) return OptionProblem{"global.samples", "samples", "must be a whole number ≥ 1"};
  // As α's sampling (alpha_options.cpp): 1e9 samples took 2 000 s, for a gain that the polished
  // best of 1e8 (200 s) already gives. alpha_options share --samples and the same bound.
  constexpr long kMostGlobalSamples = 100'000'000;
  if (global.samples > kMostGlobalSamples)
    return OptionProblem{"global.samples", "samples", "must be at most 1e+08"};
  return std::nullopt;
}

}  // namespace ejtune
