#include "model/arm.hpp"

namespace ejtune {

JointDrives defaultDrives(int n) {
  JointDrives d;
  d.stiffness = Eigen::VectorXd::Ones(n);
  d.rotor_inertia = Eigen::VectorXd::Ones(n);
  d.damping = Eigen::VectorXd::Zero(n);
  d.link_friction = Eigen::VectorXd::Zero(n);
  d.motor_friction = Eigen::VectorXd::Zero(n);
  d.reduction = Eigen::VectorXd::Constant(n, 100.0);
  d.rotor_mass = Eigen::VectorXd::Zero(n);
  return d;
}

void rebuildPlanarModel(Arm& arm) {
  const auto& m = arm.drives.rotor_mass;
  arm.rigid = std::make_shared<PlanarArm>(arm.links, arm.gravity,
                                          std::vector<double>(m.data(), m.data() + m.size()));
}

Arm makePlanarArm(std::string name, std::vector<PlanarLink> links, double gravity,
                  const Eigen::VectorXd& stiffness, const Eigen::VectorXd& rotor_inertia) {
  Arm arm;
  arm.name = std::move(name);
  arm.kind = ArmKind::planar;
  arm.gravity = gravity;
  arm.links = std::move(links);
  arm.drives = defaultDrives(static_cast<int>(arm.links.size()));
  arm.drives.stiffness = stiffness;
  arm.drives.rotor_inertia = rotor_inertia;
  rebuildPlanarModel(arm);
  return arm;
}

}  // namespace ejtune
