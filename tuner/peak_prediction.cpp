#include "tuner/peak_prediction.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/simulation_result.hpp"

namespace ejtune {

namespace {

// Samples of the first move: τ = k/16. The cubic's speed peaks at τ = 1/2 and its acceleration
// at τ = 0 and 1, all on the grid; 17 points put the gravity term's maximum along the path within
// 0.5 % of the true one for paths of up to π rad.
constexpr int kSamples = 16;

}  // namespace

double PredictedPeaks::excess(const ActuatorLimits& limits) const {
  return std::max({limitExcess(torque, limits.torque), limitExcess(speed, limits.speed),
                   limitExcess(spring_torque, limits.spring_torque)});
}

nlohmann::json PredictedPeaks::toJson(const ActuatorLimits& limits) const {
  return {{"torque", toJsonArray(torque)},
          {"speed", toJsonArray(speed)},
          {"spring_torque", toJsonArray(spring_torque)},
          {"first_ramp", first_ramp},
          {"within_limits", !(excess(limits) > 0.0)}};
}

PredictedPeaks predictPeaks(const ElasticJointPlant& plant, const Scenario& scenario, const Candidate& candidate) {
  const int n = plant.dof();
  const Eigen::VectorXd theta0 = plant.restingMotorPosition(scenario.q0);
  const Eigen::VectorXd delta = scenario.qd - theta0;  // the first iteration's move, θ_{d,0} = q_d
  double S = candidate.ramp;
  if (candidate.ramp_speed.size() == n)
    S = std::max(S, 1.5 * (delta.cwiseAbs().array() / candidate.ramp_speed.array()).maxCoeff());
  PredictedPeaks p;
  p.first_ramp = S;
  p.torque = p.speed = p.spring_torque = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd g(n), c(n);
  Eigen::MatrixXd M(n, n);
  if (!(S > 0.0)) {  // a step: the PD's jump, and the link at rest against gravity
    p.torque = candidate.kp_over_beta.cwiseProduct(delta).cwiseAbs();
    plant.rigid().gravity(scenario.q0, g);
    p.spring_torque = g.cwiseAbs();
    return p;
  }
  const Eigen::VectorXd& B = plant.drives().rotor_inertia;
  for (int k = 0; k <= kSamples; ++k) {
    const double tau = static_cast<double>(k) / kSamples;
    const Eigen::VectorXd q = theta0 + delta * (tau * tau * (3.0 - 2.0 * tau));
    const Eigen::VectorXd qdot = delta * (6.0 * tau * (1.0 - tau) / S);
    const Eigen::VectorXd qddot = delta * (6.0 * (1.0 - 2.0 * tau) / (S * S));
    plant.rigid().massMatrix(q, M);
    plant.rigid().coriolis(q, qdot, c);
    plant.rigid().gravity(q, g);
    const Eigen::VectorXd spring = M * qddot + c + g;
    p.speed = p.speed.cwiseMax(qdot.cwiseAbs());
    p.spring_torque = p.spring_torque.cwiseMax(spring.cwiseAbs());
    p.torque = p.torque.cwiseMax((B.cwiseProduct(qddot) + spring).cwiseAbs());
  }
  return p;
}

PredictedPeaks predictPeaks(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios,
                            const Candidate& candidate) {
  PredictedPeaks worst;
  for (const Scenario& s : scenarios) worst.takeWorst(predictPeaks(plant, s, candidate));
  return worst;
}

void PredictedPeaks::takeWorst(const PredictedPeaks& other) {
  if (other.torque.size() == 0) return;
  if (torque.size() == 0) {
    *this = other;
    return;
  }
  torque = torque.cwiseMax(other.torque);
  speed = speed.cwiseMax(other.speed);
  spring_torque = spring_torque.cwiseMax(other.spring_torque);
  first_ramp = std::max(first_ramp, other.first_ramp);
}

}  // namespace ejtune
