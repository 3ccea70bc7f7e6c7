// Which α the convergence conditions use (SPEC §3, §4) — the one place this rule is written.
// The conditions need sup‖∂g/∂q‖₂ from above, so they use the certified upper end of the bracket
// (the safe side). Without a certified upper end the best lower bound is all there is: the
// conditions are then evaluated with it and prove nothing (check says so, strict tune refuses).
// A user's α is taken as an upper bound.
#pragma once

#include <string>

#include "analysis/alpha.hpp"

namespace ejtune {

struct ConditionAlpha {
  double value = 0.0;      ///< the α the conditions use
  bool certified = false;  ///< value is a proven upper bound (computed, certified, finite)
  bool given = false;      ///< the user's number
  /// How it was obtained, e.g. "certified upper bound (method all)" or "lower bound, not
  /// certified (budget; method all)".
  std::string source;
  /// The same without the details: "given", "certified upper bound", "lower bound, not certified".
  std::string brief;
};

/// The α of a computed bracket: its upper end when certified and finite, else its lower end.
ConditionAlpha conditionAlpha(const AlphaResult& bracket);

/// A user's α (an upper bound by assumption, not certified here).
ConditionAlpha givenAlpha(double alpha);

}  // namespace ejtune
