#include "tuner/dwell_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ejtune {

DwellBound::DwellBound(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios, const WorkspaceBox& box,
                       int samples, std::uint64_t seed) {
  for (const Scenario& s : scenarios) rest_points_.push_back(linearizePlant(plant, s.qd));
  // The targets of a sample of the box: its starts are rest points of the first iteration too,
  // but every later iteration rests near a target.
  for (const Scenario& s : workspaceSample(box, samples, seed, "rest")) {
    rest_points_.push_back(linearizePlant(plant, s.qd));
    rest_points_.push_back(linearizePlant(plant, s.q0));
  }
}

double DwellBound::settleTime(const Eigen::VectorXd& kp_over_beta, const Eigen::VectorXd& kd) const {
  double worst = 0.0;
  for (const LinearizedPlant& linear : rest_points_) {
    worst = std::max(worst, closedLoopModes(closedLoopMatrix(linear, kp_over_beta, kd)).settlingTime(kSettleFactor));
    if (!std::isfinite(worst)) return worst;
  }
  return worst;
}

Candidate DwellBound::admit(Candidate c) const {
  if (empty() || c.trigger.kind == UpdateTrigger::Kind::velocity) return c;
  // Beyond the period range too: gains that settle slowly then pay with long iterations, which
  // is the slope that leads a search to better damped ones (a cap would make them all equal).
  c.trigger.period = std::max(c.trigger.period, minPeriod(c));
  return c;
}

nlohmann::json StrictClaim::toJson() const {
  return {{"conditions_proven", conditions_proven},
          {"dwell_settles", dwell_settles},
          {"period", period},
          {"ramp", ramp},
          {"settle_time", std::isfinite(settle_time) ? nlohmann::json(settle_time) : nlohmann::json()},
          {"settle_factor", kSettleFactor},
          {"rest_points", rest_points},
          {"settle_bound", "sampled at the rest points (not certified between them)"},
          {"verified_pairs", verified_pairs},
          {"verified_converged", verified_converged},
          {"statement", statement}};
}

StrictClaim strictClaim(bool strict, bool conditions_hold, bool alpha_certified, const GainSet& gains,
                        const DwellBound& dwell, int pairs, int converged) {
  StrictClaim c;
  c.conditions_proven = strict && conditions_hold && alpha_certified;
  c.period = gains.trigger.period;
  c.ramp = gains.ramp;
  c.rest_points = dwell.restPoints();
  c.verified_pairs = pairs;
  c.verified_converged = converged;
  const Eigen::VectorXd kp_over_beta = gains.gains.kp / gains.gains.beta;
  c.settle_time = dwell.empty() ? std::numeric_limits<double>::infinity() : dwell.settleTime(kp_over_beta, gains.gains.kd);
  // The velocity trigger waits for ‖θ̇‖ < thr; the timer must outlast the ramp and the settle.
  const bool timer = gains.trigger.kind != UpdateTrigger::Kind::velocity;
  c.dwell_settles = !timer || (std::isfinite(c.settle_time) && c.period + 1e-9 >= c.ramp + c.settle_time);
  const std::string verified = "convergence of the finite-dwell scheme over the workspace was simulated on " +
                               std::to_string(converged) + " of " + std::to_string(pairs) + " pairs, not proven";
  if (!strict) {
    c.statement = "relaxed: nothing is proven; " + verified;
  } else if (!c.conditions_proven) {
    c.statement = "the conditions (a)-(d) are not proven (α not certified or a condition fails); " + verified;
  } else if (!c.dwell_settles) {
    c.statement = "(a)-(d) hold with the certified α, but the period does not let the slowest inner-loop mode "
                  "settle (T < ramp + T_settle): the proof, for iterations that reach rest, does not apply; " + verified;
  } else {
    c.statement = "proven: (a)-(d) hold with the certified α, for iterations that reach rest; each iteration "
                  "dwells at least ramp + the 2 % settle time of the slowest linearised inner-loop mode (bounded at " +
                  std::to_string(c.rest_points) + " sampled rest points, not certified between them); " + verified;
  }
  return c;
}

}  // namespace ejtune
