// A spatial serial arm as a RigidBodyModel (SPEC §1): our own templated recursive algorithms over
// Eigen (spatial_kinematics, spatial_gravity, spatial_dynamics) on a SpatialChain. g, ∂g/∂q and
// the Hessian enclosure come from U's closed form as nested cross products; M from composite
// rigid bodies; c (and c + g) from recursive Newton–Euler. Everything runs on stack storage.
#pragma once

#include "model/rigid_body_model.hpp"
#include "model/spatial_chain.hpp"

namespace ejtune {

class SpatialArm final : public RigidBodyModel {
 public:
  explicit SpatialArm(SpatialChain chain) : chain_(std::move(chain)) {}

  int dof() const override { return chain_.dof(); }
  double potential(const ConstVecRef& q) const override;
  void gravity(const ConstVecRef& q, VecRef g) const override;
  void gravityJacobian(const ConstVecRef& q, MatRef G) const override;
  void massMatrix(const ConstVecRef& q, MatRef M) const override;
  void coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const override;
  void massMatrixAndBias(const ConstVecRef& q, const ConstVecRef& qdot, MatRef M,
                         VecRef bias) const override;
  bool gravityJacobianEnclosure(const ConstVecRef& lower, const ConstVecRef& upper, MatRef center,
                                MatRef radius) const override;

  const SpatialChain& chain() const { return chain_; }

 private:
  SpatialChain chain_;
};

}  // namespace ejtune
