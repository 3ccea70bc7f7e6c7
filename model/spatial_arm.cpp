#include "model/spatial_arm.hpp"

#include "model/spatial_dynamics.hpp"
#include "model/spatial_gravity.hpp"

namespace ejtune {

double SpatialArm::potential(const ConstVecRef& q) const {
  SpatialFrames<double> f;
  computeFrames(chain_, q, f);
  return spatialPotential(chain_, f);
}

void SpatialArm::gravity(const ConstVecRef& q, VecRef g) const {
  SpatialFrames<double> f;
  computeFrames(chain_, q, f);
  GravityMoments<double> m;
  computeGravityMoments(chain_, f, m);
  spatialGravity(chain_, m, g);
}

void SpatialArm::gravityJacobian(const ConstVecRef& q, MatRef G) const {
  SpatialFrames<double> f;
  computeFrames(chain_, q, f);
  GravityMoments<double> m;
  computeGravityMoments(chain_, f, m);
  spatialGravityJacobian(chain_, f, m, G);
}

void SpatialArm::massMatrix(const ConstVecRef& q, MatRef M) const {
  SpatialFrames<double> f;
  computeFrames(chain_, q, f);
  spatialMassMatrix(chain_, f, M);
}

void SpatialArm::coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const {
  SpatialFrames<double> f;
  computeFrames(chain_, q, f);
  spatialInverseDynamics(chain_, f, qdot, static_cast<const ConstVecRef*>(nullptr), false, c);
}

void SpatialArm::massMatrixAndBias(const ConstVecRef& q, const ConstVecRef& qdot, MatRef M,
                                   VecRef bias) const {
  SpatialFrames<double> f;  // one kinematics pass for M, c and g
  computeFrames(chain_, q, f);
  spatialMassMatrix(chain_, f, M);
  spatialInverseDynamics(chain_, f, qdot, static_cast<const ConstVecRef*>(nullptr), true, bias);
}

bool SpatialArm::gravityJacobianEnclosure(const ConstVecRef& lower, const ConstVecRef& upper,
                                          MatRef center, MatRef radius) const {
  spatialGravityJacobianEnclosure(chain_, lower, upper, center, radius);
  return true;
}

}  // namespace ejtune
