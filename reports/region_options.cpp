// RegionOptions::problem: the rules the command line's region flags are checked by.
#include "reports/region_report.hpp"

namespace ejtune {

std::optional<OptionProblem> RegionOptions::problem() const {
  if (x.name == y.name) return OptionProblem{"y", "y", "must differ from --x (" + x.key() + ")"};
  if (!(x.lo < x.hi)) return OptionProblem{"x", "x", "needs LO < HI"};
  if (!(y.lo < y.hi)) return OptionProblem{"y", "y", "needs LO < HI"};
  if (resolution < 3 || resolution > 1000) return OptionProblem{"resolution", "resolution", "must be in [3, 1000]"};
  if (coarse < 2 || coarse > resolution) return OptionProblem{"coarse", "coarse", "must be in [2, --resolution]"};
  if (threads < 1) return OptionProblem{"threads", "threads", "must be positive"};
  return std::nullopt;
}

}  // namespace ejtune
