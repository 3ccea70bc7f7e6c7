// Actuator limits of an arm (SPEC §2 "Actuator limits", §9): what the drive can physically give.
// Each vector is empty (no limit) or has one entry per joint, all > 0.
//   torque         |u_j| ≤ L_j        the motor saturates there (URDF <limit effort>)
//   speed          |q̇_j| ≤ V_j        link speed [rad/s] (URDF <limit velocity>)
//   spring_torque  |K_j δ_j| ≤ S_j    the gear's rated peak on the spring torque, δ = θ − q
#pragma once

#include <limits>

#include <Eigen/Dense>

namespace ejtune {

struct ActuatorLimits {
  Eigen::VectorXd torque;         ///< [Nm]
  Eigen::VectorXd speed;          ///< [rad/s] on the link
  Eigen::VectorXd spring_torque;  ///< [Nm] on K δ

  bool any() const { return torque.size() || speed.size() || spring_torque.size(); }
};

/// peak_j / limit_j − 1, the largest over the joints: > 0 when a peak is above its limit; −inf
/// when there is no limit (an empty `limit`).
inline double limitExcess(const Eigen::VectorXd& peak, const Eigen::VectorXd& limit) {
  if (limit.size() == 0 || limit.size() != peak.size()) return -std::numeric_limits<double>::infinity();
  return (peak.array() / limit.array() - 1.0).maxCoeff();
}

}  // namespace ejtune
