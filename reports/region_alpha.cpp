#include "reports/region_alpha.hpp"

namespace ejtune {

ConditionAlpha regionAlpha(const Arm& arm) {
  AlphaOptions options;
  options.max_seconds = 30.0;
  return conditionAlpha(computeAlpha(arm, options));
}

}  // namespace ejtune
