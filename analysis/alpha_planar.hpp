// The planar structure of α (SPEC §3). With φ_j = q_1 + … + q_j and
// s_j = g0 (A_j sin φ_j + C_j cos φ_j),
//     H = ∂g/∂q = −S(s),   S(s) = Σ_j s_j P_j,   P_j = u_j u_jᵀ, u_j = ones in entries 1..j
// (the leading (j × j) block: link j's term reaches the torques of joints 1..j).
// Each P_j is positive semidefinite, so S is monotone in s (Loewner order): over a box of s,
// λ_max(S) is largest at the upper corner s̄ and λ_max(−S) at the lower corner s̲. Hence over a
// q-box, whose φ_j range over the interval sums and whose s_j range over [s̲_j, s̄_j]
// (PlanarArm::gravityTermBounds),
//     ‖H(q)‖₂ = max(λ_max(S), λ_max(−S)) ≤ max(λ_max(S(s̄)), λ_max(−S(s̲))).
// On the torus the φ_j are independent and every s_j reaches ±R_j (R_j = g0·hypot(A_j, C_j)), so
// the bound over the whole torus is attained: α = λ_max(S(R)), at φ_j = π/2 − atan2(C_j, A_j)
// (the arm "straight up" when the centres of mass are on the link axes), and the first box of
// the branch and bound already closes the bracket.
// With joint limits the φ_j of a q-box are coupled, and this interval bound is first order in
// the box width; small boxes also get a second-order bound from a Taylor model of s at the
// box's corners (alpha_planar.cpp), so branch and bound closes to 1e-9 in thousands of boxes.
// Every λ_max is bounded through the tridiagonal pencil of alpha_structure.hpp, in O(N).
#pragma once

#include <memory>

#include "analysis/alpha_certified.hpp"

namespace ejtune {

/// The planar bound above. Its candidate is the point of the box that, joint by joint, brings φ_j
/// closest to where s_j reaches the winning corner (s̄ or s̲): on the torus the exact argmax.
std::unique_ptr<BoxBound> makePlanarBoxBound(const PlanarArm& arm);

}  // namespace ejtune
