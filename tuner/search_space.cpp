#include "tuner/search_space.hpp"

#include <cmath>

#include "model/expression.hpp"
#include "model/input_error.hpp"

namespace ejtune {

namespace {
void check(const Range& r, const std::string& name, bool positive) {
  if (!std::isfinite(r.lower) || !std::isfinite(r.upper) || r.lower > r.upper)
    throw InputError(name, 0, name, "needs finite LO ≤ HI");
  if (positive ? !(r.lower > 0.0) : !(r.lower >= 0.0))
    throw InputError(name, 0, name, positive ? "must be positive" : "must be non-negative");
}
}  // namespace

SearchBounds resolveBounds(const SearchBounds& given, const Eigen::VectorXd& stiffness,
                           const Eigen::VectorXd& rotor_inertia) {
  SearchBounds b = given;
  const int n = static_cast<int>(stiffness.size());
  if (b.kp_over_beta) {
    check(*b.kp_over_beta, "--kp-range", true);
    b.kp_lower = Eigen::VectorXd::Constant(n, b.kp_over_beta->lower);
    b.kp_upper = Eigen::VectorXd::Constant(n, b.kp_over_beta->upper);
  } else {
    b.kp_lower = 0.01 * stiffness;
    b.kp_upper = 4.0 * stiffness;
  }
  if (b.kd) {
    check(*b.kd, "--kd-range", true);
    b.kd_lower = Eigen::VectorXd::Constant(n, b.kd->lower);
    b.kd_upper = Eigen::VectorXd::Constant(n, b.kd->upper);
  } else {
    const Eigen::VectorXd scale = stiffness.cwiseProduct(rotor_inertia).cwiseSqrt();  // motor-side damping scale
    b.kd_lower = 0.01 * scale;
    b.kd_upper = 100.0 * scale;
  }
  check(b.period, "--period-range", true);
  check(b.ramp, "--ramp-range", false);
  check(b.threshold, "--threshold-range", true);
  check(b.min_dwell, "--min-dwell-range", false);
  return b;
}

GainSet splitGains(const Candidate& c, double alpha, double kp_margin) {
  GainSet set;
  set.gains.beta = alpha * (1.0 + kp_margin) / c.kp_over_beta.minCoeff();
  set.gains.kp = set.gains.beta * c.kp_over_beta;
  set.gains.kd = c.kd;
  set.trigger = c.trigger;
  set.ramp = c.ramp;
  set.ramp_speed = c.ramp_speed;
  return set;
}

GainSet loopGains(const Candidate& c) {
  GainSet set;
  set.gains = {c.kp_over_beta, c.kd, 1.0};
  set.trigger = c.trigger;
  set.ramp = c.ramp;
  set.ramp_speed = c.ramp_speed;
  return set;
}

Candidate candidateOf(const GainSet& set) {
  return {set.gains.kp / set.gains.beta, set.gains.kd, set.trigger, set.ramp, set.ramp_speed};
}

Range parseRange(const std::string& text, const std::string& flag) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) throw InputError(flag, 0, flag, "must be LO:HI, got '" + text + "'");
  try {
    return {evaluateExpression(text.substr(0, colon)), evaluateExpression(text.substr(colon + 1))};
  } catch (const std::invalid_argument& e) {
    throw InputError(flag, 0, flag, e.what());
  }
}

}  // namespace ejtune
