// A planar serial arm of revolute joints in the vertical plane, in closed form (SPEC §1).
//
// Gravity g0 acts along −y. q_1 is measured counter-clockwise from the base's +x axis, q_i
// relative to link i−1, so link i's absolute angle is φ_i = q_1 + … + q_i. With e(φ) = (cos φ,
// sin φ) and e⊥(φ) = (−sin φ, cos φ), joint i sits at o_i = Σ_{j<i} l_j e(φ_j) and link i's
// centre of mass at o_i + a_i e(φ_i) + b_i e⊥(φ_i) (a: along the link, b: across, to the left).
// A rotor mass m_r,i rides at joint i (at the base for i = 1, where it does not move).
#pragma once

#include <vector>

#include "model/rigid_body_model.hpp"

namespace ejtune {

struct PlanarLink {
  double length = 1.0;      ///< l_i [m]
  double mass = 1.0;        ///< m_i [kg]
  double com_along = 0.5;   ///< a_i [m], from joint i along the link
  double com_across = 0.0;  ///< b_i [m], perpendicular, to the left of the link direction
  double inertia = 1.0 / 12.0;  ///< I_i about the centre of mass [kg m²]
};

class PlanarArm final : public RigidBodyModel {
 public:
  /// `rotor_mass` may be empty (no rotor masses) or have one entry per link.
  PlanarArm(std::vector<PlanarLink> links, double gravity, std::vector<double> rotor_mass = {});

  int dof() const override { return static_cast<int>(links_.size()); }
  double potential(const ConstVecRef& q) const override;
  void gravity(const ConstVecRef& q, VecRef g) const override;
  void gravityJacobian(const ConstVecRef& q, MatRef G) const override;
  void massMatrix(const ConstVecRef& q, MatRef M) const override;
  void coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const override;
  void massMatrixAndBias(const ConstVecRef& q, const ConstVecRef& qdot, MatRef M,
                         VecRef bias) const override;

  /// The potential is U = g0 Σ_j (A_j sin φ_j + C_j cos φ_j): these are g0·A_j and g0·C_j.
  /// A_j = m_j a_j + l_j Σ_{i>j} (m_i + m_r,i), C_j = m_j b_j. With them
  ///   g_k    =  Σ_{j≥k} g0 (A_j cos φ_j − C_j sin φ_j),
  ///   ∂g/∂q_km = −Σ_{j≥max(k,m)} g0 (A_j sin φ_j + C_j cos φ_j),
  /// which the α analysis uses directly.
  const Eigen::VectorXd& gravitySineMoments() const { return moment_sin_; }
  const Eigen::VectorXd& gravityCosineMoments() const { return moment_cos_; }

  /// Outward-rounded range of s_j = g0 (A_j sin φ_j + C_j cos φ_j) over the box
  /// lower ≤ q ≤ upper (φ_j ranges over the interval sum [Σ_{i≤j} lower_i, Σ_{i≤j} upper_i]).
  /// Since ∂g/∂q = −Σ_j s_j P_j (P_j: ones in rows and columns 1..j), this is the planar α bound's
  /// and the enclosure's only input.
  void gravityTermBounds(const ConstVecRef& lower, const ConstVecRef& upper, VecRef s_lower,
                         VecRef s_upper) const;

  /// Entrywise enclosure of ∂g/∂q over the box, from gravityTermBounds by interval sums.
  bool gravityJacobianEnclosure(const ConstVecRef& lower, const ConstVecRef& upper, MatRef center,
                                MatRef radius) const override;

  const std::vector<PlanarLink>& links() const { return links_; }

 private:
  // What every dynamics quantity needs at q: link directions e(φ_i), joint positions o_i and
  // centre-of-mass offsets r_i = a_i e(φ_i) + b_i e⊥(φ_i). Computed once per call, on the stack.
  struct Kinematics;
  void kinematics(const ConstVecRef& q, Kinematics& k) const;
  void massMatrixFrom(const Kinematics& k, MatRef M) const;
  void coriolisFrom(const Kinematics& k, const ConstVecRef& qdot, VecRef c) const;
  void gravityFrom(const Kinematics& k, VecRef g) const;

 public:
  double gravityAcceleration() const { return gravity_; }

 private:
  std::vector<PlanarLink> links_;
  std::vector<double> rotor_mass_;
  double gravity_;
  Eigen::VectorXd moment_sin_;  // g0 A_j
  Eigen::VectorXd moment_cos_;  // g0 C_j
};

}  // namespace ejtune
