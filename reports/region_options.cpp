// RegionOptions::problem: the rules the command line's region flags are checked by.
#include <cmath>

#include "reports/region_report.hpp"

namespace ejtune {

std::optional<OptionProblem> RegionOptions::problem() const {
  if (x.name == y.name) return OptionProblem{"y", "y", "must differ from --x (" + x.key() + ")"};
  if (!(x.lo < x.hi)) return OptionProblem{"x", "x", "needs LO < HI"};
  if (!(y.lo < y.hi)) return OptionProblem{"y", "y", "needs LO < HI"};
  if (resolution < 3 || resolution > 1000) return OptionProblem{"resolution", "resolution", "must be in [3, 1000]"};
  if (coarse < 2 || coarse > resolution) return OptionProblem{"coarse", "coarse", "must be in [2, --resolution]"};
  if (static_cast<std::size_t>(coarse) * coarse > kMaxRegionPoints)
    return OptionProblem{"coarse", "coarse",
                         "at most " + std::to_string(static_cast<int>(std::sqrt(double(kMaxRegionPoints)))) +
                             ": the first round evaluates C × C points, and a stage evaluates at most " +
                             std::to_string(kMaxRegionPoints) + " (the refinement puts the rest on the boundaries)"};
  if (!(max_steps >= 1) || max_steps > 1'000'000'000'000L)
    return OptionProblem{"max_steps", "max-steps", "must be in [1, 1e12]"};
  if (threads < 1) return OptionProblem{"threads", "threads", "must be positive"};
  return std::nullopt;
}

}  // namespace ejtune
