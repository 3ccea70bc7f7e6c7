// The gravity torque of an arm carrying a point payload, as a linear function of the payload's
// parameters: g(q; m, a) = g₀(q) + Y(q) π with π = [m, m a₁, m a₂(, m a₃)].
//
// Why it is exact: the payload's potential is m g₀ h(q, a) with its height h affine in its position
// a in the last link's frame (world position = p_N(q) + R_N(q) a), so its torque is linear in m and
// in the first moments m a. The columns of Y are therefore differences of the arm's own gravity
// model with a 1-kg probe: Y_m = g(q; 1 kg at 0) − g₀(q), Y_k = g(q; 1 kg at e_k) − g(q; 1 kg at 0).
// a is in the frame of model/uncertain_plant.hpp: planar [along, across] from the last joint,
// URDF [x, y, z] in the last link's frame.
#pragma once

#include <memory>
#include <vector>

#include "model/arm.hpp"

namespace ejtune {

class PayloadRegressor {
 public:
  /// The arm's nominal plant (no payload, nominal masses) and its probes. Building a URDF plant
  /// costs about a millisecond; evaluating is the arm's gravity model, 1 + dim(a) times.
  explicit PayloadRegressor(const Arm& arm);

  int dof() const { return dof_; }
  /// dim π: 3 for planar arms, 4 for URDF arms.
  int parameters() const { return static_cast<int>(probes_.size()) + 1; }
  /// g₀(q) (N).
  Eigen::VectorXd nominal(const Eigen::VectorXd& q) const;
  /// Y(q) (N × parameters()).
  Eigen::MatrixXd columns(const Eigen::VectorXd& q) const;

 private:
  int dof_;
  std::shared_ptr<const RigidBodyModel> nominal_, at_origin_;
  std::vector<std::shared_ptr<const RigidBodyModel>> probes_;  // 1 kg at e_k
};

}  // namespace ejtune
