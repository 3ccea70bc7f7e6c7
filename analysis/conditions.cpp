#include "analysis/conditions.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace ejtune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double x) {
  std::ostringstream s;
  s.precision(6);
  s << x;
  return s.str();
}

// 1-based index of the smallest entry, for messages ("joint 3").
int argminJoint(const Eigen::VectorXd& v) {
  Eigen::Index i = 0;
  v.minCoeff(&i);
  return static_cast<int>(i) + 1;
}

// γ needed by (d) for a given β: β < (γ − 2)/(2γ) ⟺ γ (1 − 2β) > 2 ⟺ γ > 2/(1 − 2β), β < 1/2.
double gammaNeededForBeta(double beta) { return beta < 0.5 ? 2.0 / (1.0 - 2.0 * beta) : kInf; }

nlohmann::json finiteOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

}  // namespace

double gammaMax(const Eigen::VectorXd& stiffness, double alpha) { return stiffness.minCoeff() / alpha; }

double betaMax(double gamma) { return (gamma - 2.0) / (2.0 * gamma); }

double rhoBoundFormula(double gamma, double beta) {
  const double denominator = gamma - 1.0 - gamma * beta;
  return denominator > 0.0 ? (gamma * beta + 1.0) / denominator : kInf;
}

ConditionMargins conditionMargins(const Eigen::VectorXd& stiffness, const Eigen::VectorXd& kp,
                                  double beta, double gamma, double alpha) {
  ConditionMargins m;
  m.a = stiffness.minCoeff() - gamma * alpha;  // (a) λ_min(K) > γα
  m.b = kp.minCoeff() - alpha;                 // (b) λ_min(K_P) > α
  m.c = gamma - 2.0;                           // (c) γ > 2
  // (d) 0 < β < (γ − 2)/(2γ): the binding side is the smaller of the two distances.
  m.d = std::min(betaMax(gamma) - beta, beta);
  return m;
}

ConditionsResult checkConditions(const Eigen::VectorXd& stiffness, const IterativeGains& gains,
                                 double alpha, const ConditionOptions& options) {
  ConditionsResult r;
  r.alpha = alpha;
  r.beta = gains.beta;
  r.stiffness_min = stiffness.minCoeff();
  r.kp_min = gains.kp.minCoeff();
  r.gamma_max = gammaMax(stiffness, alpha);
  r.feasible = r.gamma_max > 2.0;
  r.beta_max = betaMax(r.gamma_max);
  r.gamma_given = options.gamma.has_value();
  r.gamma = r.gamma_given ? *options.gamma : r.gamma_max * (1.0 - options.gamma_backoff);
  r.beta_max_at_gamma = betaMax(r.gamma);
  r.min_stiffness_scale = 2.0 * alpha / r.stiffness_min;
  r.min_kp = alpha;
  r.min_kp_scale = alpha / r.kp_min;
  r.reduction = options.reduction;

  const ConditionMargins m = conditionMargins(stiffness, gains.kp, gains.beta, r.gamma, alpha);
  const int stiff_joint = argminJoint(stiffness), kp_joint = argminJoint(gains.kp);
  const double gamma_for_beta = gammaNeededForBeta(r.beta);
  // Smallest stiffness scale s with a γ in (2/(1 − 2β), λ_min(sK)/α): keeps the given β.
  const double scale_for_beta = gamma_for_beta * alpha / r.stiffness_min;

  Condition& a = r.conditions[0];
  a = {"a", "λ_min(K) > γ α", m.a > 0.0, r.stiffness_min, r.gamma * alpha, '>', m.a, "", ""};
  if (!a.holds) {
    a.why = "λ_min(K) = " + number(r.stiffness_min) + " (joint " + std::to_string(stiff_joint) +
            ") ≤ γ α = " + number(r.gamma) + " × " + number(alpha) + " = " + number(a.rhs);
    a.fix = "scale the stiffness by more than " + number(a.rhs / r.stiffness_min);
    if (r.feasible) a.fix = "lower γ below γ_max = " + number(r.gamma_max) + " (keeping γ > 2), or " + a.fix;
  }

  Condition& b = r.conditions[1];
  b = {"b", "λ_min(K_P) > α", m.b > 0.0, r.kp_min, alpha, '>', m.b, "", ""};
  if (!b.holds) {
    b.why = "λ_min(K_P) = " + number(r.kp_min) + " (joint " + std::to_string(kp_joint) + ") ≤ α = " +
            number(alpha);
    b.fix = "raise every K_P entry above α = " + number(alpha) + " (scale K_P by more than " +
            number(r.min_kp_scale) + ")";
  }

  Condition& c = r.conditions[2];
  c = {"c", "γ > 2", m.c > 0.0, r.gamma, 2.0, '>', m.c, "", ""};
  if (!c.holds) {
    c.why = "γ = " + number(r.gamma) + " ≤ 2";
    c.fix = r.feasible ? "choose γ in (2, γ_max = " + number(r.gamma_max) + ")"
                       : "no γ can work: λ_min(K) ≤ 2α; scale the stiffness by more than " +
                             number(r.min_stiffness_scale);
  }

  Condition& d = r.conditions[3];
  d = {"d", "0 < β < (γ − 2)/(2γ)", m.d > 0.0, r.beta, r.beta_max_at_gamma, '<', m.d, "", ""};
  if (!d.holds) {
    if (r.beta_max_at_gamma <= 0.0) {
      d.why = "(γ − 2)/(2γ) = " + number(r.beta_max_at_gamma) + " ≤ 0 for γ = " + number(r.gamma);
      d.fix = "no β works while γ ≤ 2: fix (c) first";
    } else {
      d.why = "β = " + number(r.beta) + " ≥ (γ − 2)/(2γ) = " + number(r.beta_max_at_gamma);
      d.fix = "lower β below " + number(r.beta_max_at_gamma);
      if (gamma_for_beta < r.gamma_max)
        d.fix += ", or raise γ above 2/(1 − 2β) = " + number(gamma_for_beta) + " (below γ_max = " +
                 number(r.gamma_max) + ")";
    }
  }

  r.all_hold = m.allHold();
  r.rho_formula = rhoBoundFormula(r.gamma, r.beta);
  r.guarantee = r.all_hold;
  r.rho_bound = r.guarantee ? r.rho_formula : 1.0;
  if (r.guarantee)
    r.iterations_bound = static_cast<long>(std::ceil(std::log(r.reduction) / std::log(r.rho_bound)));

  if (!r.feasible) {
    r.why = "λ_min(K) = " + number(r.stiffness_min) + " (joint " + std::to_string(stiff_joint) +
            ") ≤ 2α = " + number(2.0 * alpha) +
            ": (a) and (c) need λ_min(K) > γα > 2α, so no γ (and no gains) can satisfy them. "
            "Scale the stiffness by more than " + number(r.min_stiffness_scale) +
            (std::isfinite(scale_for_beta)
                 ? " (by more than " + number(scale_for_beta) + " to keep β = " + number(r.beta) + ")"
                 : std::string(" (and lower β below 1/2)"));
  }
  return r;
}

nlohmann::json ConditionsResult::toJson() const {
  nlohmann::json j;
  nlohmann::json conds;
  for (const Condition& c : conditions) {
    nlohmann::json e = {{"holds", c.holds},     {"lhs", c.lhs},        {"rhs", c.rhs},
                        {"margin", c.margin},   {"relation", std::string(1, c.relation)},
                        {"statement", c.statement}};
    if (!c.holds) {
      e["why"] = c.why;
      e["fix"] = c.fix;
    }
    conds[c.name] = e;
  }
  j["conditions"] = conds;
  j["all_hold"] = all_hold;
  j["alpha"] = alpha;
  j["gamma"] = gamma;
  j["gamma_source"] = gamma_given ? "given" : "best";
  j["gamma_max"] = gamma_max;
  j["beta_max"] = beta_max;
  j["beta_interval"] = feasible ? nlohmann::json::array({0.0, beta_max}) : nlohmann::json();
  j["beta_max_at_gamma"] = beta_max_at_gamma;
  j["rho_bound"] = rho_bound;
  j["rho_formula"] = finiteOrNull(rho_formula);
  j["guarantee"] = guarantee;
  j["reduction"] = reduction;
  j["iterations_bound"] = iterations_bound ? nlohmann::json(*iterations_bound) : nlohmann::json();
  j["feasible"] = feasible;
  j["why"] = feasible ? nlohmann::json() : nlohmann::json(why);
  j["min_stiffness_scale"] = min_stiffness_scale;
  j["min_kp"] = min_kp;
  j["min_kp_scale"] = min_kp_scale;
  return j;
}

std::string ConditionsResult::briefReport() const {
  std::ostringstream s;
  s << "conditions";
  for (const Condition& c : conditions) s << " (" << c.name << ") " << (c.holds ? "holds" : "violated");
  s << "; γ = " << number(gamma) << (gamma_given ? "" : " (best)") << ", γ_max = " << number(gamma_max)
    << ", β_max = " << number(beta_max) << ", ρ_bound = " << number(rho_bound)
    << (guarantee ? "" : " (no guarantee)");
  return s.str();
}

std::string ConditionsResult::fullReport() const {
  std::ostringstream s;
  s << "Sufficient conditions (SPEC §4) with α = " << number(alpha) << ", γ = " << number(gamma)
    << (gamma_given ? " (given)" : " (best: just below λ_min(K)/α)") << ", β = " << number(beta) << "\n";
  for (const Condition& c : conditions) {
    s << "  (" << c.name << ") " << c.statement << ": " << number(c.lhs) << " " << c.relation << " "
      << number(c.rhs) << "  " << (c.holds ? "holds" : "VIOLATED") << ", margin " << number(c.margin)
      << "\n";
    if (!c.holds) s << "      why: " << c.why << "\n      fix: " << c.fix << "\n";
  }
  s << "  all hold: " << (all_hold ? "yes" : "no") << "\n";
  s << "  γ_max = λ_min(K)/α = " << number(gamma_max) << "; admissible β: ";
  if (feasible)
    s << "(0, " << number(beta_max) << ") over all admissible γ, (0, " << number(beta_max_at_gamma)
      << ") at γ = " << number(gamma) << "\n";
  else
    s << "none\n  infeasible: " << why << "\n";
  s << "  ρ_bound = " << number(rho_bound);
  if (guarantee)
    s << " (proven, given α ≥ sup‖∂g/∂q‖): error measure ×" << number(reduction) << " within "
      << *iterations_bound << " iterations\n";
  else
    s << " (no guarantee; the formula (γβ+1)/(γ−1−γβ) gives "
      << (std::isfinite(rho_formula) ? number(rho_formula) : std::string("∞ (denominator ≤ 0)")) << ")\n";
  s << "  thresholds: any γ needs the stiffness scaled by > " << number(min_stiffness_scale)
    << (feasible ? " (met)" : " (NOT met)") << "; (b) needs every K_P > " << number(min_kp) << " (scale > "
    << number(min_kp_scale) << (conditions[1].holds ? ", met)" : ", NOT met)");
  return s.str();
}

}  // namespace ejtune
