// One start/target pair (SPEC §5): the arm starts at rest at q0 with θ0 = q0 + K⁻¹g(q0) and is
// sent to q_d.
#pragma once

#include <string>

#include <Eigen/Dense>

namespace ejtune {

struct Scenario {
  Eigen::VectorXd q0;   ///< start, at rest
  Eigen::VectorXd qd;   ///< target q_d
  std::string origin;   ///< where it came from: "given", "file:LINE", "random:SEED#K", "seed"
};

}  // namespace ejtune
