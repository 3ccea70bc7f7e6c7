// AlphaOptions::problem: the rules the command line's alpha flags are checked by.
#include "analysis/alpha.hpp"

namespace ejtune {

std::optional<OptionProblem> AlphaOptions::problem() const {
  // More samples than this is memory for nothing (the optimizer polishes the best ones).
  constexpr long kMostSamples = 100'000'000;
  if (samples < 0) return OptionProblem{"samples", "samples", "must be a non-negative integer"};
  if (samples > kMostSamples) return OptionProblem{"samples", "samples", "must be at most 1e+08"};
  if (!(relative_gap >= 0)) return OptionProblem{"relative_gap", "rtol", "must be non-negative"};
  if (!(max_seconds > 0)) return OptionProblem{"max_seconds", "max-seconds", "must be positive"};
  if (max_boxes < 0) return OptionProblem{"max_boxes", "max-boxes", "must be a non-negative integer"};
  if (polish_starts < 0) return OptionProblem{"polish_starts", "polish-starts", "must be non-negative"};
  return std::nullopt;
}

}  // namespace ejtune
