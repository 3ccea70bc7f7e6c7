// α over an uncertain arm (SPEC §3, §5 "Uncertainty"): the sup of ‖∂g/∂q‖₂ over the joint domain Q
// *and* the box P of the parameters g depends on — the payload mass m_p ∈ [lo, hi] and the link
// mass factors f_i ∈ [1 − r_m, 1 + r_m] (the stiffness tolerance does not enter g, hence not α).
//
// The property the bound uses: ‖·‖₂ is convex and ∂g/∂q is affine in p = (m_p, f_1, …, f_N), so
// for every q the sup over P is attained at a vertex of P.
//
// Proof. U(q, p) = g0 Σ_i f_i m_i h_i(q) + g0 m_p h_p(q) + U_r(q), where h_i(q) is the height of
// link i's centre of mass, h_p(q) the payload's and U_r the (certain) rotor masses' part: scaling
// a link's mass and inertia leaves its centre of mass in place, and the payload is a point whose
// position on the last link is fixed (model/uncertain_plant.hpp). So U is affine in p, and so is
//     H(q, p) = ∂²U/∂q² = H_0(q) + Σ_k p_k H_k(q).
// Fix q. For p = Σ_v λ_v v a convex combination of the vertices v of P (λ_v ≥ 0, Σ λ_v = 1),
// affinity gives H(q, p) = Σ_v λ_v H(q, v), and the triangle inequality with homogeneity
//     ‖H(q, p)‖₂ ≤ Σ_v λ_v ‖H(q, v)‖₂ ≤ max_v ‖H(q, v)‖₂.
// Every point of a box is such a combination, hence
//     sup_{q ∈ Q, p ∈ P} ‖H(q, p)‖₂ = max_v sup_{q ∈ Q} ‖H(q, v)‖₂ = max_v α(v),
// the sups over q and v commuting. ∎
//
// So the bracket is [max_v lower_v, max_v upper_v], each α(v) bracketed by the certified branch
// and bound of the concrete plant v (alpha_certified.hpp), which keeps its proof: the upper end is
// a proven bound over Q × P and the lower end is attained by a real plant of the set at a real
// configuration. To spend little on vertices that cannot bind, every vertex first gets its bound
// over the whole domain (one box); the vertex with the largest goes first, with every method
// asked for; each further vertex whose root bound is not above the lower end found so far is
// settled by it (its α ≤ root bound ≤ lower end), the others are branched and bounded from the
// lower end found so far, so they only have to prove that they do not exceed it, or beat it.
// On the torus of a planar arm the root bound is α(v) itself, and every vertex is settled in one
// box. Vertices: 2 for a payload range, 2^N for mass factors, 2^(N+1) for both; the time budget
// is shared, and a vertex that runs out of time still contributes a proven (wider) bound.
#pragma once

#include "analysis/alpha.hpp"

namespace ejtune {

/// The bracket above. `options` as for computeAlpha (method, samples, gap, time budget).
/// AlphaResult::worst_case is the vertex where the lower end is attained; details["uncertainty"]
/// has the vertices, their bounds and how each was settled.
AlphaResult computeAlphaOverUncertainty(const Arm& arm, const AlphaOptions& options);

}  // namespace ejtune
