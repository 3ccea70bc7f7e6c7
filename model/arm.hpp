// What an arm *is* (SPEC §1, §9): its rigid multibody model plus the elastic drive of each joint.
// Immutable once loaded; analyses read it and never change it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controller/sampling.hpp"
#include "model/actuator_limits.hpp"
#include "model/planar_arm.hpp"
#include "model/rigid_body_model.hpp"
#include "model/spatial_chain.hpp"
#include "model/uncertainty.hpp"

namespace ejtune {

/// Per-joint drive data, all N-vectors in chain order, SI units on the link side.
struct JointDrives {
  Eigen::VectorXd stiffness;       ///< K = diag(k_i) > 0 [Nm/rad]
  Eigen::VectorXd rotor_inertia;   ///< B = diag(b_i) > 0 [kg m²], reflected to the link side
  Eigen::VectorXd damping;         ///< D ≥ 0, spring damping [Nm s/rad]
  Eigen::VectorXd link_friction;   ///< F_q ≥ 0, viscous [Nm s/rad]
  Eigen::VectorXd motor_friction;  ///< F_θ ≥ 0, viscous [Nm s/rad]
  Eigen::VectorXd reduction;       ///< n_i > 0, complete model only (default 100)
  Eigen::VectorXd rotor_mass;      ///< kg, a point mass at joint i (planar arms)
};

/// Box of joint positions [lower_i, upper_i]; absent means the whole torus.
/// The stiffest joint accepted, from an arm file or --stiffness [Nm/rad]. Real gears and shafts
/// are 1e3–1e7; beyond 1e9 the joint is rigid for any purpose, its deflection under a 100-Nm load
/// (1e-7 rad and less) is lost in the rounding of q and θ near 1 rad, and its elastic mode needs
/// more explicit integration steps than any budget (analysis/stiffness.hpp).
inline constexpr double kLargestStiffness = 1e9;
inline constexpr const char* kTooStiff =
    "at most 1e9 Nm/rad: stiffer than any gear, the joint is rigid, and its elastic mode would need more "
    "integration steps than any budget";

struct JointLimits {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
};

enum class ArmKind { planar, urdf };

struct Arm {
  std::string name;
  ArmKind kind = ArmKind::planar;
  std::string source_file;  ///< the arm file it came from ("" when built in code)
  std::string urdf_file;    ///< resolved URDF path, kind urdf only
  double gravity = 9.81;    ///< g0 [m/s²]
  std::vector<PlanarLink> links;  ///< planar arms only
  JointDrives drives;
  std::optional<JointLimits> limits;  ///< the α domain when given
  ActuatorLimits actuator_limits;     ///< what the drives can give (arm file or URDF <limit>)
  std::shared_ptr<const RigidBodyModel> rigid;
  /// URDF arms: the chain's joints and bodies as read (before rotor masses are merged), so that a
  /// plant with other masses or a payload can be rebuilt (model/uncertain_plant.hpp).
  std::vector<SpatialJointDescription> urdf_joints;
  /// What is not known about the arm (SPEC §5, §9 `uncertainty:`); empty: the nominal arm only.
  Uncertainty uncertainty;
  /// The robot's digital controller (SPEC §2, §9 `controller:`); rate 0: the continuous law.
  Sampling sampling;

  int dof() const { return rigid ? rigid->dof() : 0; }
  /// The closed-form planar model, or nullptr for other kinds.
  const PlanarArm* planar() const { return dynamic_cast<const PlanarArm*>(rigid.get()); }
  /// A copy with K replaced (the `--stiffness` flag, stiffness scans).
  Arm withStiffness(const Eigen::VectorXd& stiffness) const {
    Arm copy = *this;
    copy.drives.stiffness = stiffness;
    return copy;
  }
};

/// Default drive data for an N-joint arm: D = F_q = F_θ = 0, n = 100, no rotor masses.
JointDrives defaultDrives(int n);

/// A planar arm built in code (tests, examples): K and B given, the rest default.
Arm makePlanarArm(std::string name, std::vector<PlanarLink> links, double gravity,
                  const Eigen::VectorXd& stiffness, const Eigen::VectorXd& rotor_inertia);

/// Rebuilds arm.rigid after links, gravity or rotor masses changed (planar arms).
void rebuildPlanarModel(Arm& arm);

}  // namespace ejtune
