// The rigid multibody part of an arm: M(q), c(q, q̇), U(q), g(q) = ∂U/∂q and ∂g/∂q.
// Planar arms implement it in closed form (planar_arm.hpp); spatial chains from URDF too.
// Every method is const, thread-safe and allocation-free; outputs must be sized by the caller.
#pragma once

#include "model/types.hpp"

namespace ejtune {

class RigidBodyModel {
 public:
  virtual ~RigidBodyModel() = default;

  /// Number of joints N.
  virtual int dof() const = 0;

  /// Gravity potential U(q) [J].
  virtual double potential(const ConstVecRef& q) const = 0;

  /// Gravity torque g(q) = ∂U/∂q [Nm].
  virtual void gravity(const ConstVecRef& q, VecRef g) const = 0;

  /// ∂g/∂q (q) = ∂²U/∂q², symmetric [Nm/rad].
  virtual void gravityJacobian(const ConstVecRef& q, MatRef G) const = 0;

  /// Link inertia matrix M(q) (symmetric positive definite) [kg m²].
  virtual void massMatrix(const ConstVecRef& q, MatRef M) const = 0;

  /// Coriolis and centrifugal torque c(q, q̇) = C(q, q̇) q̇ [Nm].
  virtual void coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const = 0;

  /// M(q) and the bias torque c(q, q̇) + g(q) together: the plant's hot path. Models override it
  /// to share work (trigonometry, kinematics) between the three; the default calls them in turn.
  virtual void massMatrixAndBias(const ConstVecRef& q, const ConstVecRef& qdot, MatRef M,
                                 VecRef bias) const {
    massMatrix(q, M);
    VecN g(dof());
    coriolis(q, qdot, bias);
    gravity(q, g);
    bias += g;
  }

  /// Entrywise enclosure of ∂g/∂q over the box lower ≤ q ≤ upper: for every q in the box,
  /// |∂g/∂q(q) − center| ≤ radius entrywise. Used by the certified α bound (SPEC §3). Returns
  /// false when the model offers none. The bound must be rigorous (outward rounding aside).
  virtual bool gravityJacobianEnclosure(const ConstVecRef& lower, const ConstVecRef& upper,
                                        MatRef center, MatRef radius) const {
    return false;
  }

  /// Kinetic energy ½ q̇ᵀ M(q) q̇ [J].
  double kineticEnergy(const ConstVecRef& q, const ConstVecRef& qdot) const {
    MatN M(dof(), dof());
    massMatrix(q, M);
    return 0.5 * qdot.dot(M * qdot);
  }
};

}  // namespace ejtune
