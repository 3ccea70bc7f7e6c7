#include "analysis/check.hpp"
#include "analysis/condition_alpha.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "analysis/simulation_result.hpp"  // toJsonArray
#include "model/uncertain_plant.hpp"
#include "model/input_error.hpp"

namespace ejtune {

namespace {

// Fills the α fields: a given number, or the bracket from computeAlpha.
void resolveAlpha(const Arm& arm, const CheckOptions& options, CheckResult& r) {
  if (options.alpha) {
    r.alpha_source = "given";
    r.alpha_lower = r.alpha_upper = r.alpha = *options.alpha;
    r.alpha_certified = false;
  } else {
    const AlphaResult computed = computeAlpha(arm, options.alpha_options);
    r.alpha_source = "computed";
    r.alpha_lower = computed.lower;
    r.alpha_upper = computed.upper;
    // The rule and its reason: analysis/condition_alpha.hpp (without a certified upper end the
    // conditions prove nothing, see runCheck).
    const ConditionAlpha used = conditionAlpha(computed);
    r.alpha_certified = used.certified;
    r.alpha = used.value;
    r.alpha_details = computed.toJson();
    r.alpha_worst_case = computed.worst_case;
  }
  // α so small that λ_min(K)/α overflows: no gravity (to working precision), nothing to check.
  if (!std::isfinite(arm.drives.stiffness.minCoeff() / r.alpha)) {
    if (r.alpha_source == "computed")
      throw InputError(arm.source_file, 0, "gravity",
                       "α = " + std::to_string(r.alpha) + ": no gravity torque to learn, nothing to check");
    throw InputError("--alpha", 0, "--alpha", "too small: λ_min(K)/α overflows");
  }
  if (!(r.alpha > 0.0) || !std::isfinite(r.alpha))
    throw std::invalid_argument("α must be positive and finite, got " + std::to_string(r.alpha));
}

// Where the sampled loop is checked: q_d and q0 when given, else the zero configuration (clamped
// into the joint limits).
std::vector<Eigen::VectorXd> sampledRestPoints(const Arm& arm, const CheckOptions& options) {
  std::vector<Eigen::VectorXd> points;
  if (options.q_desired) points.push_back(*options.q_desired);
  if (options.q0 && (!options.q_desired || !options.q0->isApprox(*options.q_desired))) points.push_back(*options.q0);
  if (points.empty()) {
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.dof());
    if (arm.limits) zero = zero.cwiseMax(arm.limits->lower).cwiseMin(arm.limits->upper);
    points.push_back(zero);
  }
  return points;
}

}  // namespace

CheckResult runCheck(const Arm& arm, const IterativeGains& gains, const CheckOptions& options) {
  CheckResult r;
  r.arm = arm.name;
  r.stiffness = arm.drives.stiffness;
  r.condition_stiffness = softestStiffness(arm);  // the worst case of (a) (check.hpp)
  r.uncertainty = arm.uncertainty;
  if (r.uncertainty.payload) r.uncertainty.payload->at = payloadPosition(arm);  // the default, spelled out
  r.gains = gains;
  resolveAlpha(arm, options, r);
  r.conditions = checkConditions(r.condition_stiffness, gains, r.alpha, options.conditions);
  if (r.alpha_source == "computed" && !r.alpha_certified && r.conditions.guarantee) {
    // Conditions met with a lower bound on α only: no proof, so no contraction factor either.
    r.conditions.guarantee = false;
    r.conditions.rho_bound = 1.0;
    r.conditions.iterations_bound.reset();
  }
  if (options.global_gain) r.global_gain = estimateGlobalGain(arm, gains, r.alpha, options.global);
  if (options.q_desired) {
    const Eigen::VectorXd q0 = options.q0 ? *options.q0 : *options.q_desired;
    r.statics = iterateStaticMap(arm, gains, q0, *options.q_desired, r.alpha, options.static_map);
  }
  if (arm.sampling.sampled()) r.sampled = checkSampledLoop(arm, gains, sampledRestPoints(arm, options));
  return r;
}

nlohmann::json CheckResult::toJson() const {
  nlohmann::json j = conditions.toJson();  // conditions, all_hold, alpha, gamma_max, beta_max, rho_bound, ...
  j["alpha"] = alpha;
  j["alpha_bracket"] = {{"lower", alpha_lower},
                        {"upper", std::isfinite(alpha_upper) ? nlohmann::json(alpha_upper) : nlohmann::json()},
                        {"certified", alpha_certified},
                        {"source", alpha_source}};
  if (!alpha_details.is_null()) j["alpha_bracket"]["details"] = alpha_details;
  if (global_gain) j["global_gain"] = global_gain->toJson();
  if (statics) j["static"] = statics->toJson();
  if (sampled) j["sampled"] = sampled->toJson();
  if (!uncertainty.empty()) j["worst_case"] = worstCaseJson();
  // Which number is a proof and which an estimate (see the headers of each part).
  j["proven"] = {{"rho_bound", conditions.guarantee},
                 {"rho_bound_needs", alpha_certified ? "nothing more (α certified)"
                                                     : "α to be an upper bound on sup‖∂g/∂q‖₂"},
                 {"series_bound", global_gain ? global_gain->contractsProven() : false},
                 {"global_gain_estimate", false},
                 {"rho_local", false}};
  j["arm"] = arm;
  j["stiffness"] = toJsonArray(stiffness);
  j["kp"] = toJsonArray(gains.kp);
  j["beta"] = gains.beta;
  return j;
}

nlohmann::json CheckResult::worstCaseJson() const {
  // Where α is attained: this check's own computation, or the one recorded in alpha_details
  // (tune passes its α in and copies the bracket's JSON, worst case included).
  nlohmann::json at = alpha_worst_case ? alpha_worst_case->toJson()
                      : alpha_details.is_object() && alpha_details.contains("worst_case")
                          ? alpha_details["worst_case"]
                          : nlohmann::json();
  nlohmann::json j;
  if (at.is_null() && !uncertainty.changesGravity()) {  // α is the nominal one: no parameter enters g
    j["alpha_payload"] = uncertainty.payload ? uncertainty.payload->mass_lower : 0.0;
    j["alpha_mass_scale"] = toJsonArray(Eigen::VectorXd(Eigen::VectorXd::Ones(stiffness.size())));
  } else {
    j["alpha_payload"] = at.is_null() ? nlohmann::json() : at["payload_mass"];
    j["alpha_mass_scale"] = at.is_null() ? nlohmann::json() : at["mass_scale"];
  }
  j["alpha"] = alpha;
  j["alpha_source"] = alpha_source;
  j["stiffness_scale"] = 1.0 - uncertainty.stiffness_tolerance;
  j["stiffness"] = toJsonArray(condition_stiffness);
  j["stiffness_min"] = condition_stiffness.minCoeff();
  j["uncertainty"] = uncertainty.toJson();
  j["binds"] = "(a) with λ_min((1 − r_K) K) and the largest α of the set; (b) with that α; (c), (d) plant-free";
  j["static_and_global_gain"] = "on the nominal plant";
  return j;
}

std::string CheckResult::briefReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "α = " << alpha << " (" << alpha_source << "); " << conditions.briefReport();
  if (global_gain) s << "\n" << global_gain->briefReport();
  if (statics) s << "\n" << statics->briefReport();
  if (sampled) s << "\n" << sampled->briefReport();
  return s.str();
}

std::string CheckResult::fullReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "check " << arm << ": K = [";
  for (int i = 0; i < stiffness.size(); ++i) s << (i ? ", " : "") << stiffness[i];
  s << "], K_P = [";
  for (int i = 0; i < gains.kp.size(); ++i) s << (i ? ", " : "") << gains.kp[i];
  s << "], β = " << gains.beta << "\n";
  s << "α = " << alpha << " (" << alpha_source;
  if (alpha_source == "computed")
    s << ": bracket [" << alpha_lower << ", " << alpha_upper << "], "
      << (alpha_certified ? "upper end certified" : "upper end NOT certified");
  else
    s << " by the user, taken as an upper bound";
  s << ")\n";
  if (!uncertainty.empty()) {
    const nlohmann::json w = worstCaseJson();
    s << "worst case of the uncertain arm: α at payload "
      << (w["alpha_payload"].is_null() ? std::string("?") : w["alpha_payload"].dump()) << " kg, mass scale "
      << (w["alpha_mass_scale"].is_null() ? std::string("?") : w["alpha_mass_scale"].dump()) << "; springs × "
      << (1.0 - uncertainty.stiffness_tolerance) << ", λ_min(K) = " << condition_stiffness.minCoeff() << "\n";
  }
  s << "\n" << conditions.fullReport() << "\n";
  if (global_gain) s << "\n" << global_gain->fullReport() << "\n";
  if (statics) s << "\n" << statics->fullReport() << "\n";
  if (sampled) s << "\n" << sampled->briefReport() << "\n";
  s << "\nProven: ρ_bound " << (conditions.guarantee ? "(conditions hold)" : "— no guarantee (conditions fail)");
  if (global_gain)
    s << "; series bound " << (global_gain->contractsProven() ? "< 1 (global contraction)" : "≥ 1 (proves nothing)");
  s << ". Estimated: the sampled global gain. Exact but local: ρ_local (rate near q_d).";
  return s.str();
}

}  // namespace ejtune
