#include "model/uncertain_plant.hpp"

#include <cmath>
#include <stdexcept>

#include "model/spatial_arm.hpp"

namespace ejtune {

namespace {

// S(r) = ‖r‖² 1 − r rᵀ: the inertia tensor of a unit point mass at r.
Eigen::Matrix3d pointInertia(const Eigen::Vector3d& r) {
  return r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
}

void checkParameters(const Arm& arm, const PlantParameters& p) {
  const int n = arm.dof();
  if (p.stiffness_scale.size() != n || p.mass_scale.size() != n)
    throw std::invalid_argument("plantFor: stiffness_scale and mass_scale need one entry per joint");
  if (!(p.payload_mass >= 0.0) || !std::isfinite(p.payload_mass))
    throw std::invalid_argument("plantFor: the payload mass must be finite and non-negative");
  if (!(p.stiffness_scale.array() > 0.0).all() || !(p.mass_scale.array() >= 0.0).all() ||
      !p.stiffness_scale.allFinite() || !p.mass_scale.allFinite())
    throw std::invalid_argument("plantFor: stiffness scales must be positive, mass scales non-negative");
}

double payloadLower(const Arm& arm) { return arm.uncertainty.payload ? arm.uncertainty.payload->mass_lower : 0.0; }
double payloadUpper(const Arm& arm) { return arm.uncertainty.payload ? arm.uncertainty.payload->mass_upper : 0.0; }

}  // namespace

Eigen::VectorXd payloadPosition(const Arm& arm) {
  if (arm.uncertainty.payload && arm.uncertainty.payload->at.size() > 0) return arm.uncertainty.payload->at;
  if (arm.kind == ArmKind::planar) return Eigen::Vector2d(arm.links.back().length, 0.0);
  return Eigen::Vector3d::Zero();
}

Arm plantFor(const Arm& arm, const PlantParameters& p) {
  checkParameters(arm, p);
  const int n = arm.dof();
  Arm plant = arm;
  plant.uncertainty = Uncertainty{};
  plant.drives.stiffness = arm.drives.stiffness.cwiseProduct(p.stiffness_scale);
  const Eigen::VectorXd at = payloadPosition(arm);
  if (arm.kind == ArmKind::planar) {
    for (int i = 0; i < n; ++i) {
      plant.links[i].mass *= p.mass_scale[i];
      plant.links[i].inertia *= p.mass_scale[i];
    }
    if (p.payload_mass > 0.0) {
      // Merge the point mass m_p at x into the last link (m, c, I): m' = m + m_p,
      // c' = (m c + m_p x)/m', I' = I + m ‖c − c'‖² + m_p ‖x − c'‖² (parallel axes).
      PlanarLink& last = plant.links.back();
      const Eigen::Vector2d c(last.com_along, last.com_across), x = at.head<2>();
      const double total = last.mass + p.payload_mass;
      const Eigen::Vector2d merged = (last.mass * c + p.payload_mass * x) / total;
      last.inertia += last.mass * (c - merged).squaredNorm() + p.payload_mass * (x - merged).squaredNorm();
      last.com_along = merged.x();
      last.com_across = merged.y();
      last.mass = total;
    }
    rebuildPlanarModel(plant);
    return plant;
  }
  if (static_cast<int>(arm.urdf_joints.size()) != n)
    throw std::invalid_argument("plantFor: a URDF arm without its joint descriptions (not loaded from a file?)");
  std::vector<SpatialJointDescription> joints = arm.urdf_joints;
  for (int i = 0; i < n; ++i) {
    joints[i].mass *= p.mass_scale[i];
    joints[i].inertia *= p.mass_scale[i];
  }
  if (p.payload_mass > 0.0) {  // the same merge in 3-D, in the last link's (joint) frame
    SpatialJointDescription& last = joints.back();
    const Eigen::Vector3d x = at.head<3>();
    const double total = last.mass + p.payload_mass;
    const Eigen::Vector3d merged = (last.mass * last.com + p.payload_mass * x) / total;
    last.inertia += last.mass * pointInertia(last.com - merged) + p.payload_mass * pointInertia(x - merged);
    last.com = merged;
    last.mass = total;
  }
  const auto& m = arm.drives.rotor_mass;
  plant.rigid = std::make_shared<SpatialArm>(SpatialChain::fromJointDescriptions(
      joints, arm.gravity, std::vector<double>(m.data(), m.data() + m.size())));
  return plant;
}

Eigen::VectorXd softestStiffness(const Arm& arm) {
  return (1.0 - arm.uncertainty.stiffness_tolerance) * arm.drives.stiffness;
}

PlantParameters heaviestSoftestCorner(const Arm& arm) {
  const int n = arm.dof();
  PlantParameters p;
  p.payload_mass = payloadUpper(arm);
  p.stiffness_scale = Eigen::VectorXd::Constant(n, 1.0 - arm.uncertainty.stiffness_tolerance);
  p.mass_scale = Eigen::VectorXd::Constant(n, 1.0 + arm.uncertainty.mass_tolerance);
  return p;
}

PlantParameters lightestStiffestCorner(const Arm& arm) {
  const int n = arm.dof();
  PlantParameters p;
  p.payload_mass = payloadLower(arm);
  p.stiffness_scale = Eigen::VectorXd::Constant(n, 1.0 + arm.uncertainty.stiffness_tolerance);
  p.mass_scale = Eigen::VectorXd::Constant(n, 1.0 - arm.uncertainty.mass_tolerance);
  return p;
}

std::vector<PlantParameters> gravityParameterVertices(const Arm& arm) {
  const int n = arm.dof();
  const double r = arm.uncertainty.mass_tolerance;
  std::vector<double> payloads = {payloadLower(arm)};
  if (payloadUpper(arm) > payloadLower(arm)) payloads.push_back(payloadUpper(arm));
  const unsigned mass_vertices = r > 0.0 ? 1u << n : 1u;
  std::vector<PlantParameters> vertices;
  for (double payload : payloads) {
    for (unsigned corner = 0; corner < mass_vertices; ++corner) {
      PlantParameters p = PlantParameters::nominal(n);
      p.payload_mass = payload;
      if (r > 0.0)
        for (int i = 0; i < n; ++i) p.mass_scale[i] = (corner >> i) & 1u ? 1.0 + r : 1.0 - r;
      vertices.push_back(p);
    }
  }
  return vertices;
}

PlantParameters samplePlant(const Arm& arm, std::mt19937_64& rng) {
  // The top 53 bits of the generator (whose output the standard fixes), as in alpha sampling.
  const auto uniform = [&](double lo, double hi) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * u;
  };
  const int n = arm.dof();
  const double rk = arm.uncertainty.stiffness_tolerance, rm = arm.uncertainty.mass_tolerance;
  PlantParameters p = PlantParameters::nominal(n);
  p.payload_mass = uniform(payloadLower(arm), payloadUpper(arm));
  for (int i = 0; i < n; ++i) p.stiffness_scale[i] = uniform(1.0 - rk, 1.0 + rk);
  for (int i = 0; i < n; ++i) p.mass_scale[i] = uniform(1.0 - rm, 1.0 + rm);
  return p;
}

}  // namespace ejtune
