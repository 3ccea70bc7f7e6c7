// Spatial serial arms from URDF (SPEC §1, "Spatial serial arms"): revolute joints, fixed joints
// merged into their parent, gravity along −z of the root link.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/rigid_body_model.hpp"
#include "model/spatial_chain.hpp"

namespace ejtune {

struct UrdfChainInfo {
  std::shared_ptr<const RigidBodyModel> model;
  std::vector<std::string> joint_names;          ///< revolute joints in chain order
  Eigen::VectorXd lower, upper;                  ///< the URDF's limits (±inf where none)
  bool has_limits = false;                       ///< every joint carries a limit
  /// <limit effort velocity> per joint: the torque [Nm] and link speed [rad/s] limits; +inf where
  /// a joint gives none (a continuous joint without <limit>, or a value ≤ 0).
  Eigen::VectorXd effort, velocity;
  std::vector<SpatialJointDescription> joints;   ///< what the chain was built from (rotor masses not merged)
};

/// Loads a URDF file as a serial chain. `gravity` is g0 [m/s²]. `rotor_mass` (may be empty)
/// adds a point mass at each joint origin. Throws InputError naming `arm_file` for bad chains.
UrdfChainInfo loadUrdfChain(const std::string& urdf_path, double gravity,
                            const std::vector<double>& rotor_mass, const std::string& arm_file);

}  // namespace ejtune
