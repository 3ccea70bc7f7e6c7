// Rigid-body dynamics of a spatial chain (Featherstone, "Rigid Body Dynamics Algorithms", 2008),
// in world coordinates about the world origin, templated on the scalar.
//
// Spatial vectors are pairs: a motion (ω, v) with v the velocity of the body point at the origin,
// a force (n, f) with n the moment about the origin. Joint i's motion axis is s_i = (z_i, p_i × z_i).
// Body i's spatial inertia is (m_i, h_i = m_i c_i, J_i = R_i I_i R_iᵀ + m_i S(c_i)), acting on a
// motion as I(ω, v) = (J ω + h × v, m v − h × ω); S(r) = ‖r‖² 1 − r rᵀ.
//   motion cross  (ω, v) × (ω', v')  = (ω × ω', ω × v' + v × ω')
//   force cross   (ω, v) ×* (n, f)   = (ω × n + v × f, ω × f)
#pragma once

#include "model/spatial_kinematics.hpp"

namespace ejtune {

template <class S>
struct SpatialInertia {
  S mass;
  Vec3<S> first_moment;  ///< h = m c
  Mat3<S> rotational;    ///< J, about the world origin
};

/// Body i's spatial inertia about the world origin.
template <class S>
SpatialInertia<S> bodyInertia(const SpatialChain& chain, const SpatialFrames<S>& f, int i) {
  const SpatialBody& b = chain.body(i);
  const Mat3<S>& R = f.rotation[i];
  const Vec3<S>& c = f.com[i];
  SpatialInertia<S> I;
  I.mass = S(b.mass);
  I.first_moment = b.mass * c;
  I.rotational = R * b.inertia.template cast<S>() * R.transpose() +
                 b.mass * (c.squaredNorm() * Mat3<S>::Identity() - c * c.transpose());
  return I;
}

/// Recursive Newton–Euler: τ = M(q) q̈ + c(q, q̇) [+ g(q) when with_gravity], gravity entering
/// as the base's fictitious upward acceleration g0 e_z. `qdd` may be null (q̈ = 0).
template <class S, class V, class Out>
void spatialInverseDynamics(const SpatialChain& chain, const SpatialFrames<S>& f, const V& qd,
                            const V* qdd, bool with_gravity, Out&& tau) {
  const int n = chain.dof();
  Vec3<S> omega = Vec3<S>::Zero(), vel = Vec3<S>::Zero();          // V_i
  Vec3<S> alpha = Vec3<S>::Zero(), acc = Vec3<S>::Zero();          // A_i
  if (with_gravity) acc.z() = S(chain.gravity());
  std::array<Vec3<S>, kMaxDof> moment, force;                      // F_i = I A + V ×* I V
  for (int i = 0; i < n; ++i) {
    const Vec3<S>& z = f.axis[i];
    const Vec3<S> zv = f.origin[i].cross(z);  // p_i × z_i
    const S rate = S(qd[i]);
    omega += rate * z;
    vel += rate * zv;
    // Ȧ from the axis moving with the body: (V × s_i) q̇_i, plus s_i q̈_i.
    alpha += rate * omega.cross(z);
    acc += rate * (omega.cross(zv) + vel.cross(z));
    if (qdd != nullptr) {
      alpha += S((*qdd)[i]) * z;
      acc += S((*qdd)[i]) * zv;
    }
    const SpatialInertia<S> I = bodyInertia(chain, f, i);
    const Vec3<S> L = I.rotational * omega + I.first_moment.cross(vel);  // I V
    const Vec3<S> P = I.mass * vel - I.first_moment.cross(omega);
    moment[i] = I.rotational * alpha + I.first_moment.cross(acc) + omega.cross(L) + vel.cross(P);
    force[i] = I.mass * acc - I.first_moment.cross(alpha) + omega.cross(P);
  }
  Vec3<S> n_sum = Vec3<S>::Zero(), f_sum = Vec3<S>::Zero();  // the subtree's force
  for (int i = n - 1; i >= 0; --i) {
    n_sum += moment[i];
    f_sum += force[i];
    tau[i] = f.axis[i].dot(n_sum) + f.origin[i].cross(f.axis[i]).dot(f_sum);
  }
}

/// Composite rigid bodies: M_kl = s_kᵀ I^c_l s_l for k ≤ l, with I^c_l the spatial inertia of
/// bodies l..N together.
template <class S, class Out>
void spatialMassMatrix(const SpatialChain& chain, const SpatialFrames<S>& f, Out&& M) {
  const int n = chain.dof();
  SpatialInertia<S> composite{S(0.0), Vec3<S>::Zero(), Mat3<S>::Zero()};
  for (int l = n - 1; l >= 0; --l) {
    const SpatialInertia<S> I = bodyInertia(chain, f, l);
    composite.mass += I.mass;
    composite.first_moment += I.first_moment;
    composite.rotational += I.rotational;
    const Vec3<S>& z = f.axis[l];
    const Vec3<S> zv = f.origin[l].cross(z);
    const Vec3<S> L = composite.rotational * z + composite.first_moment.cross(zv);  // I^c_l s_l
    const Vec3<S> P = composite.mass * zv - composite.first_moment.cross(z);
    for (int k = 0; k <= l; ++k)
      M(k, l) = M(l, k) = f.axis[k].dot(L) + f.origin[k].cross(f.axis[k]).dot(P);
  }
}

}  // namespace ejtune
