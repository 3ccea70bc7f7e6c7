// `ejtune check` (SPEC §4, §8): the sufficient conditions (a)–(d) with ρ_bound, the global gain
// of the infinite-dwell map and, given q_d, the static sequence with ρ_local — each labelled as
// proven or estimated.
//
// α: the conditions need an *upper* bound on sup‖∂g/∂q‖₂, so they use the upper end of the α
// bracket (the safe side); both ends are reported. A user-given α is taken as that upper bound.
//
// An uncertain arm (SPEC §5): α is the sup over q and the payload/mass parameters
// (alpha_uncertain.hpp) and K is the softest of the set, (1 − r_K) K. That pair is the worst case
// of every plant at once: (a) λ_min(K) > γα and (b) λ_min(K_P) > α only get easier as α falls or K
// grows, (c) and (d) do not involve the plant, so one γ and β satisfying them with
// (sup α, λ_min((1 − r_K)K)) satisfy them on every plant of the set, and ρ_bound holds for each.
// α does not depend on K, so the worst α and the softest springs may be taken at different corners.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "analysis/sampled_check.hpp"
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

  /// The first option out of its domain (check_options.cpp), named with its flag.
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("CheckOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "CheckOptions"); }
};

struct CheckResult {
  std::string arm;
  Eigen::VectorXd stiffness;       ///< the arm's nominal K
  /// The K the conditions use: the softest of the set, (1 − r_K) K (= K without a tolerance).
  Eigen::VectorXd condition_stiffness;
  Uncertainty uncertainty;         ///< the arm's; not empty: the conditions are for the worst case
  std::optional<PlantParameters> alpha_worst_case;  ///< where the computed α is attained
  IterativeGains gains;
  std::string alpha_source;        ///< "given" or "computed"
  double alpha_lower = 0.0, alpha_upper = 0.0;
  bool alpha_certified = false;    ///< alpha_upper is a proven bound (computed, certified)
  double alpha = 0.0;              ///< what the conditions used: the upper end when finite, else the lower
  nlohmann::json alpha_details;    ///< the α computation's own JSON, when computed
  ConditionsResult conditions;
  std::optional<GlobalGainResult> global_gain;
  std::optional<StaticSequence> statics;
  /// The sampled inner loop at q_d (and q0), when the arm has a digital controller (SPEC §4).
  std::optional<SampledCheck> sampled;

  /// SPEC §8: {"conditions": {a, b, c, d}, "all_hold", "alpha", "gamma_max", "beta_max",
  /// "rho_bound", "static": {"rho_local", "iterations"}} plus labelled extras; with uncertainty
  /// "worst_case": {"alpha_payload", "alpha_mass_scale", "stiffness_scale", "stiffness", ...}.
  nlohmann::json toJson() const;
  /// The "worst_case" object: which corner binds.
  nlohmann::json worstCaseJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Runs the check. Throws InputError when α is so small that λ_min(K)/α overflows (no gravity) and
/// std::invalid_argument for a given α that is not positive and finite.
CheckResult runCheck(const Arm& arm, const IterativeGains& gains, const CheckOptions& options);

}  // namespace ejtune
