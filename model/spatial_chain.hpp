// What a spatial serial arm *is* (SPEC §1, "Spatial serial arms"): N revolute joints and the
// rigid body each one moves, immutable once built (the "Model" of Pinocchio's Model/Data split;
// the algorithms in spatial_*.hpp take one and keep their scratch on the stack).
//
// Frames. Body 0 is the fixed base (root link), whose frame is the world frame; gravity g0 acts
// along its −z. Body i (i = 1..N) is carried by joint i. Its frame F_i is placed in F_{i−1} by a
// fixed rotation R^f_i and offset p^f_i, then turned by q_i about its own z axis:
//   R_i = R_{i−1} R^f_i Rz(q_i),   p_i = p_{i−1} + R_{i−1} p^f_i.
// (A URDF joint with any axis a is brought to this form by a constant rotation A_i with
// A_i e_z = a, folded into R^f_i and into body i's data; see fromJointDescriptions.)
// Body i: mass m_i, centre of mass h_i and rotational inertia I_i about it, both in F_i.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/types.hpp"

namespace ejtune {

/// One revolute joint and the body it moves, in URDF terms: the joint frame is placed in the
/// previous *link* frame by (origin_rotation, origin_translation); the joint turns about `axis`
/// (unit, in the joint frame); the moved link's inertial data are in the joint frame.
struct SpatialJointDescription {
  std::string name;
  Eigen::Matrix3d origin_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin_translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double mass = 0.0;                                  ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< [m], in the joint (child link) frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the com, joint frame [kg m²]
};

/// Body i in the canonical form above (joint axis = local z).
struct SpatialBody {
  Eigen::Matrix3d fixed_rotation;   ///< R^f_i
  Eigen::Vector3d fixed_offset;     ///< p^f_i [m]
  double mass;                      ///< m_i [kg], rotor mass included
  Eigen::Vector3d com;              ///< h_i in F_i [m]
  Eigen::Matrix3d inertia;          ///< I_i about the com, in F_i [kg m²]
};

class SpatialChain {
 public:
  /// Builds the canonical chain. `rotor_mass` (empty, or one per joint) adds a point mass at
  /// each joint origin, carried by body i (it lies on axis i, so joint i itself does not move
  /// it: the planar model's "rotor mass at joint i"). Throws std::invalid_argument for zero
  /// axes, negative masses or more than kMaxDof joints.
  static SpatialChain fromJointDescriptions(const std::vector<SpatialJointDescription>& joints,
                                            double gravity, const std::vector<double>& rotor_mass = {});

  int dof() const { return static_cast<int>(bodies_.size()); }
  const SpatialBody& body(int i) const { return bodies_[i]; }
  double gravity() const { return gravity_; }

  /// Configuration-independent bounds used by the Hessian enclosure (spatial_gravity.hpp):
  /// W_i ≥ ‖w_i(q)‖ for every q, with w_i = z_i × D_i and D_i = Σ_{j≥i} m_j (c_j − p_i) the first
  /// mass moment of the subtree of joint i about its axis point (world frame).
  double momentBound(int i) const { return moment_bound_[i]; }
  /// D_i's global bound: ‖D_i(q)‖ ≤ subtreeMomentBound(i) for every q.
  double subtreeMomentBound(int i) const { return subtree_bound_[i]; }

 private:
  std::vector<SpatialBody> bodies_;
  double gravity_ = 9.81;
  std::vector<double> moment_bound_;
  std::vector<double> subtree_bound_;
};

}  // namespace ejtune
