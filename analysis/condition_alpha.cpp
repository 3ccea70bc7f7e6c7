#include "analysis/condition_alpha.hpp"

#include <cmath>

namespace ejtune {

ConditionAlpha conditionAlpha(const AlphaResult& bracket) {
  ConditionAlpha a;
  a.certified = bracket.certified && std::isfinite(bracket.upper);
  a.value = a.certified ? bracket.upper : bracket.lower;
  a.brief = a.certified ? "certified upper bound" : "lower bound, not certified";
  a.source = a.certified ? "certified upper bound (method " + bracket.method + ")"
                         : "lower bound, not certified (" + bracket.stop_reason + "; method " + bracket.method + ")";
  return a;
}

ConditionAlpha givenAlpha(double alpha) {
  ConditionAlpha a;
  a.value = alpha;
  a.given = true;
  a.source = a.brief = "given";
  return a;
}

}  // namespace ejtune
