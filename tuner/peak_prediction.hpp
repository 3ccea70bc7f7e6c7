// Stage 1's prediction of the peaks a candidate asks of the drives (SPEC §5 "Limits"), from the
// rigid robot following its first move: the peaks come in the first iteration, the big move
// from q_0 to q_d (the later iterations only correct the gravity sag, a small fraction of it).
// Along the cubic reference θ_ref(τ) = θ_0 + (q_d − θ_0)(3τ² − 2τ³) of S_1 seconds, S_1 the
// speed-limited ramp of SPEC §2, a link that follows the reference needs
//   link speed      |q̇_j| = |Δ_j| 6τ(1 − τ)/S_1                      (peak 1.5 |Δ_j|/S_1)
//   spring torque   |K_j δ_j| = |[M(q) q̈ + c(q, q̇) + g(q)]_j|        (what the spring carries)
//   motor torque    |u_j| = |B_j q̈_j + K_j δ_j|                       (the rotor follows too)
// evaluated on τ = 0, 1/16, ..., 1. A step (S_1 = 0) has no such motion: the motor torque jumps
// to K_P'_j |Δ_j| at once. This is a prediction, not a bound: the elastic modes and the
// tracking error add to it (tests/peak_prediction_test.cpp measures by how much).
#pragma once

#include <nlohmann/json.hpp>
#include <vector>

#include <Eigen/Dense>

#include "model/actuator_limits.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/scenario_set.hpp"
#include "tuner/search_space.hpp"

namespace ejtune {

struct PredictedPeaks {
  Eigen::VectorXd torque;         ///< demanded motor torque [Nm]
  Eigen::VectorXd speed;          ///< link speed [rad/s]
  Eigen::VectorXd spring_torque;  ///< K δ [Nm]
  double first_ramp = 0.0;        ///< S_1 [s]
  /// The largest predicted peak/limit − 1 over the limits and joints (−inf without limits).
  double excess(const ActuatorLimits& limits) const;
  /// Per joint the larger of these and `other`'s (either may be empty: nothing predicted yet).
  void takeWorst(const PredictedPeaks& other);
  /// {"torque", "speed", "spring_torque", "first_ramp", "within_limits"}.
  nlohmann::json toJson(const ActuatorLimits& limits) const;
};

/// The peaks of `candidate` on one scenario (see the header).
PredictedPeaks predictPeaks(const ElasticJointPlant& plant, const Scenario& scenario, const Candidate& candidate);

/// The worst over the scenarios, per joint.
PredictedPeaks predictPeaks(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios,
                            const Candidate& candidate);

}  // namespace ejtune
