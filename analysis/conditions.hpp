// The sufficient conditions for global convergence of the iterative scheme (SPEC §4, from the
// seed report's proof), with γ a free design number and α = sup ‖∂g/∂q‖₂ (SPEC §3):
//   (a) λ_min(K) > γ α      (b) λ_min(K_P) > α      (c) γ > 2      (d) 0 < β < (γ − 2)/(2γ)
// Together they make the pair (‖e_i‖, ‖Δθ_{d,i}‖) contract with the factor
//   ρ_bound = (γβ + 1)/(γ − 1 − γβ) < 1,
// and since q_d − q_i = e_i + Δθ_{d,i} (eq. 6 and 9 of the seed), the link error too.
//
// How ρ_bound is reported: it is a *proof* only when all four conditions hold (and α is an upper
// bound). Otherwise `rho_bound` is 1 ("no guarantee"), whatever the formula gives, and the raw
// formula value is kept apart in `rho_formula` (+∞ when γ − 1 − γβ ≤ 0, where the seed's
// inequalities flip sign and the formula means nothing).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/iterative_controller.hpp"

namespace ejtune {

struct ConditionOptions {
  /// γ. Absent: the best γ, just below γ_max = λ_min(K)/α (ρ_bound falls as γ grows, and (a)
  /// caps γ), namely γ_max (1 − gamma_backoff).
  std::optional<double> gamma;
  double gamma_backoff = 1e-6;
  /// The a-priori iteration count is the number of iterations after which the bound guarantees
  /// that the error measure ‖e_i‖ + ‖Δθ_{d,i}‖ (≥ ‖q_d − q_i‖) has shrunk by this factor.
  double reduction = 1e-3;
};

/// One of (a)–(d): `lhs relation rhs`, margin > 0 exactly when it holds.
struct Condition {
  std::string name;       ///< "a", "b", "c", "d"
  std::string statement;  ///< e.g. "λ_min(K) > γ α"
  bool holds = false;
  double lhs = 0.0, rhs = 0.0;
  char relation = '>';    ///< '>' for (a)–(c), '<' for (d) (lhs = β, rhs = (γ − 2)/(2γ))
  double margin = 0.0;    ///< lhs − rhs for '>', rhs − lhs for '<'
  std::string why;        ///< why it fails (empty when it holds)
  std::string fix;        ///< the smallest change that makes it hold (empty when it holds)
};

/// The four margins alone, allocation-free, for optimizers that evaluate them many times.
struct ConditionMargins {
  double a = 0.0, b = 0.0, c = 0.0, d = 0.0;  ///< as Condition::margin, in the conditions' units
  bool allHold() const { return a > 0.0 && b > 0.0 && c > 0.0 && d > 0.0; }
};

struct ConditionsResult {
  double alpha = 0.0;          ///< the α used (should be an upper bound)
  double gamma = 0.0;          ///< the γ used
  bool gamma_given = false;    ///< false: the best γ was chosen
  double beta = 0.0;
  double stiffness_min = 0.0;  ///< λ_min(K)
  double kp_min = 0.0;         ///< λ_min(K_P)
  std::array<Condition, 4> conditions;
  bool all_hold = false;

  double gamma_max = 0.0;          ///< λ_min(K)/α: (a) needs γ < gamma_max
  double beta_max = 0.0;           ///< sup of admissible β over every admissible γ: (γ_max − 2)/(2γ_max), ≤ 0 if none
  double beta_max_at_gamma = 0.0;  ///< (γ − 2)/(2γ) for the γ used: condition (d)'s bound

  bool feasible = false;           ///< some γ and β satisfy (a), (c), (d) for this K (γ_max > 2)
  std::string why;                 ///< when not feasible: why no gains can satisfy the conditions
  double min_stiffness_scale = 0.0;  ///< K must be scaled by more than this for any γ, β to exist (2α/λ_min(K))
  double min_kp = 0.0;             ///< every K_P entry must exceed this (α)
  double min_kp_scale = 0.0;       ///< K_P must be scaled by more than this for (b) (α/λ_min(K_P))

  double rho_formula = 0.0;        ///< (γβ + 1)/(γ − 1 − γβ), +∞ when the denominator is ≤ 0
  double rho_bound = 1.0;          ///< rho_formula when all conditions hold, else 1 (no guarantee)
  bool guarantee = false;          ///< rho_bound is a proven contraction factor (given α ≥ sup‖∂g/∂q‖)
  double reduction = 1e-3;
  std::optional<long> iterations_bound;  ///< ⌈ln(reduction)/ln ρ_bound⌉ when guaranteed

  /// SPEC §8 "conditions" object (a, b, c, d with holds, lhs, rhs, + margin, why, fix) and the
  /// scalar keys beside it (all_hold, gamma_max, beta_max, rho_bound, + extras), merged.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// λ_min(K)/α: the largest γ that condition (a) allows.
double gammaMax(const Eigen::VectorXd& stiffness, double alpha);

/// (γ − 2)/(2γ): the largest β that condition (d) allows for this γ.
double betaMax(double gamma);

/// (γβ + 1)/(γ − 1 − γβ), or +∞ when γ − 1 − γβ ≤ 0.
double rhoBoundFormula(double gamma, double beta);

/// The margins of (a)–(d) for K, K_P (diagonals), β and γ. Allocation-free.
ConditionMargins conditionMargins(const Eigen::VectorXd& stiffness, const Eigen::VectorXd& kp,
                                  double beta, double gamma, double alpha);

/// Evaluates (a)–(d), γ_max, the β interval, ρ_bound and the a-priori iteration count. K_D plays
/// no part. α must be positive and finite.
ConditionsResult checkConditions(const Eigen::VectorXd& stiffness, const IterativeGains& gains,
                                 double alpha, const ConditionOptions& options = {});

}  // namespace ejtune
