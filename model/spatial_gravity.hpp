// Gravity of a spatial chain in closed form, and a rigorous enclosure of its Hessian over a box.
//
// With gravity g0 along −z, U(q) = g0 Σ_i m_i e_zᵀ c_i(q). Turning joint l moves every point x of
// bodies i ≥ l by ∂x/∂q_l = z_l × (x − p_l) and turns every body-fixed vector v by z_l × v. With
// the first mass moment of the subtree of joint l about its axis point,
//   D_l = Σ_{i≥l} m_i (c_i − p_l),     w_l = z_l × D_l,
// the derivatives of U are nested cross products (indices sorted, a ≤ b ≤ c ≤ d):
//   g_d          = ∂U/∂q_d            = g0 e_zᵀ w_d
//   G_cd         = ∂²U/∂q_c∂q_d       = g0 e_zᵀ (z_c × w_d)
//   T_bcd        = ∂³U/∂q_b∂q_c∂q_d   = g0 e_zᵀ (z_b × (z_c × w_d))
//   F_abcd       = ∂⁴U/∂q_a..∂q_d     = g0 e_zᵀ (z_a × (z_b × (z_c × w_d)))
// (each further derivative ∂/∂q_a, a ≤ the others, turns the whole nested vector about z_a; for
// a = d, z_d is invariant under q_d and ∂D_d/∂q_d = z_d × D_d). Every |·| is at most
// ‖(z_a)_xy‖ ‖w_d‖ since (z × v)_z only sees the horizontal parts. This is U's structure as a
// trigonometric polynomial, used both for g, ∂g/∂q and for the enclosure below.
#pragma once

#include <algorithm>

#include "model/spatial_kinematics.hpp"

namespace ejtune {

/// D_l and w_l = z_l × D_l (world frame) for every joint l.
template <class S>
struct GravityMoments {
  std::array<Vec3<S>, kMaxDof> subtree;  ///< D_l [kg m]
  std::array<Vec3<S>, kMaxDof> lever;    ///< w_l [kg m]
};

template <class S>
void computeGravityMoments(const SpatialChain& chain, const SpatialFrames<S>& f,
                           GravityMoments<S>& m) {
  Vec3<S> first_moment = Vec3<S>::Zero();  // C_l = Σ_{i≥l} m_i c_i
  S mass = S(0.0);                         // M_l = Σ_{i≥l} m_i
  for (int l = chain.dof() - 1; l >= 0; --l) {
    first_moment += chain.body(l).mass * f.com[l];
    mass += chain.body(l).mass;
    m.subtree[l] = first_moment - mass * f.origin[l];
    m.lever[l] = f.axis[l].cross(m.subtree[l]);
  }
}

/// (a × b)_z, the only component of a cross product that gravity sees.
template <class S>
S crossZ(const Vec3<S>& a, const Vec3<S>& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// U(q) = g0 Σ_i m_i (c_i)_z [J], the fixed base excluded (it only adds a constant).
template <class S>
S spatialPotential(const SpatialChain& chain, const SpatialFrames<S>& f) {
  S U = S(0.0);
  for (int i = 0; i < chain.dof(); ++i) U += chain.body(i).mass * f.com[i].z();
  return chain.gravity() * U;
}

/// g_d = g0 (w_d)_z [Nm].
template <class S, class Out>
void spatialGravity(const SpatialChain& chain, const GravityMoments<S>& m, Out&& g) {
  for (int d = 0; d < chain.dof(); ++d) g[d] = chain.gravity() * m.lever[d].z();
}

/// G_cd = G_dc = g0 (z_c × w_d)_z for c ≤ d [Nm/rad].
template <class S, class Out>
void spatialGravityJacobian(const SpatialChain& chain, const SpatialFrames<S>& f,
                            const GravityMoments<S>& m, Out&& G) {
  for (int d = 0; d < chain.dof(); ++d)
    for (int c = 0; c <= d; ++c) G(c, d) = G(d, c) = chain.gravity() * crossZ(f.axis[c], m.lever[d]);
}

/// ∂³U/∂q_i∂q_j∂q_k = T_bcd with (b, c, d) the sorted (i, j, k) [Nm/rad²].
double spatialGravityThirdDerivative(const SpatialChain& chain, const SpatialFrames<double>& f,
                                     const GravityMoments<double>& m, int i, int j, int k);

/// The enclosure of RigidBodyModel::gravityJacobianEnclosure for a spatial chain: a second-order
/// Taylor form about the box centre q_c (half-widths r):
///   G_cd(q) = G_cd(q_c) + Σ_j T_{cdj}(q_c) δ_j + ½ Σ_{ij} F_{cdij}(ξ) δ_i δ_j,   |δ_j| ≤ r_j,
/// whose linear part's range is exactly ± Σ_j |T_{cdj}(q_c)| r_j, and whose remainder is bounded
/// through |F_abcd| ≤ g0 h_a W_d: h_a bounds ‖(z_a)_xy‖ (exact for the first joint, whose axis
/// is fixed in the base; 1 otherwise), W_d bounds ‖w_d‖ on the box. ‖w_d‖ depends on q_j, j > d,
/// only, with ‖∂w_d/∂q_j‖ = ‖z_d × w_j‖ ≤ ‖w_j‖, so from the tip
///   W_d = min(W̄_d, ‖w_d(q_c)‖ + Σ_{j>d} W_j r_j)      (W̄_d: the chain's global bound).
/// The result is intersected with |G_cd| ≤ g0 h_c W_d, which keeps wide boxes finite. The
/// excess over the true range is O(r²); a relative margin of 1e-12 covers rounding.
void spatialGravityJacobianEnclosure(const SpatialChain& chain, const ConstVecRef& lower,
                                     const ConstVecRef& upper, MatRef center, MatRef radius);

}  // namespace ejtune
