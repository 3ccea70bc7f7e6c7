#include "model/spatial_chain.hpp"

#include <stdexcept>

namespace ejtune {

namespace {

// S(r) = ‖r‖² 1 − r rᵀ: the inertia tensor of a unit point mass at r (parallel-axis term).
Eigen::Matrix3d pointInertia(const Eigen::Vector3d& r) {
  return r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
}

}  // namespace

SpatialChain SpatialChain::fromJointDescriptions(const std::vector<SpatialJointDescription>& joints,
                                                 double gravity,
                                                 const std::vector<double>& rotor_mass) {
  const int n = static_cast<int>(joints.size());
  if (n == 0) throw std::invalid_argument("a chain needs at least one revolute joint");
  if (n > kMaxDof)
    throw std::invalid_argument("at most " + std::to_string(kMaxDof) + " joints are supported, got " +
                                std::to_string(n));
  if (!rotor_mass.empty() && static_cast<int>(rotor_mass.size()) != n)
    throw std::invalid_argument("rotor_mass needs one entry per joint");

  SpatialChain chain;
  chain.gravity_ = gravity;
  Eigen::Matrix3d previous_alignment = Eigen::Matrix3d::Identity();  // A_{i−1}, A_0 = 1
  for (int i = 0; i < n; ++i) {
    const SpatialJointDescription& j = joints[i];
    const double axis_norm = j.axis.norm();
    if (!(axis_norm > 0.0)) throw std::invalid_argument("joint '" + j.name + "' has a zero axis");
    if (!(j.mass >= 0.0)) throw std::invalid_argument("joint '" + j.name + "' moves a negative mass");
    // A_i e_z = a: body i's frame is the joint frame turned so that the axis is its z.
    const Eigen::Matrix3d A =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), j.axis / axis_norm)
            .toRotationMatrix();
    SpatialBody b;
    b.fixed_rotation = previous_alignment.transpose() * j.origin_rotation * A;
    b.fixed_offset = previous_alignment.transpose() * j.origin_translation;
    b.mass = j.mass;
    b.com = A.transpose() * j.com;
    b.inertia = A.transpose() * j.inertia * A;
    const double m_r = rotor_mass.empty() ? 0.0 : rotor_mass[i];
    if (!(m_r >= 0.0)) throw std::invalid_argument("rotor masses must be non-negative");
    if (m_r > 0.0) {  // a point mass at the joint origin (h = 0), merged by the parallel-axis rule
      const double total = b.mass + m_r;
      const Eigen::Vector3d com = b.mass * b.com / total;
      b.inertia += b.mass * pointInertia(b.com - com) + m_r * pointInertia(com);
      b.com = com;
      b.mass = total;
    }
    chain.bodies_.push_back(b);
    previous_alignment = A;
  }

  // Global moment bounds, from the tip: D_i = e_i (fixed in F_i) + D_{i+1} rotated, where
  // e_i = m_i h_i + M_{i+1} p^f_{i+1}, so ‖D_i‖ ≤ ‖e_i‖ + bound_{i+1} and, for the part
  // perpendicular to axis i (local z), ‖w_i‖ ≤ ‖(e_i)_xy‖ + bound_{i+1}.
  chain.moment_bound_.assign(n, 0.0);
  chain.subtree_bound_.assign(n, 0.0);
  double distal_mass = 0.0;   // M_{i+1}
  double distal_bound = 0.0;  // bound on ‖D_{i+1}‖
  for (int i = n - 1; i >= 0; --i) {
    const SpatialBody& b = chain.bodies_[i];
    Eigen::Vector3d e = b.mass * b.com;
    if (i + 1 < n) e += distal_mass * chain.bodies_[i + 1].fixed_offset;
    chain.subtree_bound_[i] = e.norm() + distal_bound;
    chain.moment_bound_[i] = e.head<2>().norm() + distal_bound;
    distal_mass += b.mass;
    distal_bound = chain.subtree_bound_[i];
  }
  return chain;
}

}  // namespace ejtune
