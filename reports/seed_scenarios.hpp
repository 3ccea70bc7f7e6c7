// The seed report's five simulations (SPEC §7) and the seed arm (SPEC §1), as data.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/arm.hpp"

namespace ejtune {

struct SeedScenario {
  std::string name;            ///< high, medium, medium-zero, low, low-kd200
  Eigen::VectorXd stiffness;   ///< K [Nm/rad]
  Eigen::VectorXd kp, kd;      ///< K_P, K_D (diagonals)
  double beta = 0.0;           ///< β
  double gamma = 0.0;          ///< γ the report chose
  Eigen::VectorXd q_initial;   ///< q_0, at rest
  Eigen::VectorXd q_desired;   ///< q_d
  double horizon = 0.0;        ///< [s]
  std::string report_saw;      ///< what the seed report says happened
  std::string seed_figures;    ///< which of the seed report's figures show it
};

/// SPEC §7, in table order. All: seed arm, reduced model, no dissipation, timer T = 3 s.
std::vector<SeedScenario> seedScenarios();

/// The seed arm (SPEC §1): 3 uniform links of 1 m, 10, 7.5, 5 kg, B = I, g0 = 9.81, with K.
Arm seedArm(const Eigen::VectorXd& stiffness);

}  // namespace ejtune
