// Forward kinematics of a spatial chain (spatial_chain.hpp), templated on the scalar so that the
// same code runs on double, on automatic-differentiation types (tests) and the like.
//   R_i = R_{i−1} R^f_i Rz(q_i),  p_i = p_{i−1} + R_{i−1} p^f_i,  z_i = R_i e_z,  c_i = p_i + R_i h_i
// with R_0 = 1, p_0 = 0 (the base frame is the world frame).
#pragma once

#include <array>
#include <cmath>

#include "model/spatial_chain.hpp"

namespace ejtune {

template <class S>
using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S>
using Mat3 = Eigen::Matrix<S, 3, 3>;

/// Per-body world placements (the "Data" part), stack storage for up to kMaxDof bodies.
template <class S>
struct SpatialFrames {
  std::array<Mat3<S>, kMaxDof> rotation;  ///< R_i: world ← body i
  std::array<Vec3<S>, kMaxDof> origin;    ///< p_i: joint i's axis point [m]
  std::array<Vec3<S>, kMaxDof> axis;      ///< z_i: joint i's unit axis
  std::array<Vec3<S>, kMaxDof> com;       ///< c_i: body i's centre of mass [m]
};

/// Fills frames for configuration q (any vector-like of n scalars convertible to S).
template <class S, class Q>
void computeFrames(const SpatialChain& chain, const Q& q, SpatialFrames<S>& f) {
  using std::cos;
  using std::sin;
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();
  for (int i = 0; i < chain.dof(); ++i) {
    const SpatialBody& b = chain.body(i);
    p += R * b.fixed_offset.template cast<S>();
    const Mat3<S> Rj = R * b.fixed_rotation.template cast<S>();  // before the joint turns
    const S c = cos(S(q[i])), s = sin(S(q[i]));
    R.col(0) = c * Rj.col(0) + s * Rj.col(1);   // Rj Rz(q): columns x, y turn in their plane
    R.col(1) = c * Rj.col(1) - s * Rj.col(0);
    R.col(2) = Rj.col(2);
    f.rotation[i] = R;
    f.origin[i] = p;
    f.axis[i] = Rj.col(2);
    f.com[i] = p + R * b.com.template cast<S>();
  }
}

}  // namespace ejtune
