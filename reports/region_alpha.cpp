#include "reports/region_alpha.hpp"

namespace ejtune {

ConditionAlpha regionAlpha(const Arm& arm, const std::atomic<bool>* cancel) {
  AlphaOptions options;
  options.max_seconds = 30.0;
  options.cancel = cancel;
  return conditionAlpha(computeAlpha(arm, options));
}

}  // namespace ejtune
