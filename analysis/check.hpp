// `ejtune check` (SPEC §4, §8): the sufficient conditions (a)–(d) with ρ_bound, the global gain
// of the infinite-dwell map and, given q_d, the static sequence with ρ_local — each labelled as
// proven or estimated.
//
// α: the conditions need an *upper* bound on sup‖∂g/∂q‖₂, so they use the upper end of the α
// bracket (the safe side); both ends are reported. A user-given α is taken as that upper bound.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "analysis/alpha.hpp"
#include "analysis/conditions.hpp"
#include "analysis/static_map.hpp"
#include "analysis/static_map_gain.hpp"

namespace ejtune {

struct CheckOptions {
  std::optional<double> alpha;             ///< α given by the user; absent: computeAlpha(alpha_options)
  AlphaOptions alpha_options;
  ConditionOptions conditions;
  std::optional<Eigen::VectorXd> q_desired;  ///< adds the static part
  std::optional<Eigen::VectorXd> q0;         ///< Newton start of the first iteration (default q_d)
  StaticMapOptions static_map;
  bool global_gain = true;                 ///< estimate the global gain of the map
  GlobalGainOptions global;
};

struct CheckResult {
  std::string arm;
  Eigen::VectorXd stiffness;
  IterativeGains gains;
  std::string alpha_source;        ///< "given" or "computed"
  double alpha_lower = 0.0, alpha_upper = 0.0;
  bool alpha_certified = false;    ///< alpha_upper is a proven bound (computed, certified)
  double alpha = 0.0;              ///< what the conditions used: the upper end when finite, else the lower
  nlohmann::json alpha_details;    ///< the α computation's own JSON, when computed
  ConditionsResult conditions;
  std::optional<GlobalGainResult> global_gain;
  std::optional<StaticSequence> statics;

  /// SPEC §8: {"conditions": {a, b, c, d}, "all_hold", "alpha", "gamma_max", "beta_max",
  /// "rho_bound", "static": {"rho_local", "iterations"}} plus labelled extras.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Runs the check. Throws InputError when α is so small that λ_min(K)/α overflows (no gravity) and
/// std::invalid_argument for a given α that is not positive and finite.
CheckResult runCheck(const Arm& arm, const IterativeGains& gains, const CheckOptions& options);

}  // namespace ejtune
