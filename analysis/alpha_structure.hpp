// The matrix behind a planar arm's ∂g/∂q (alpha_planar.hpp): S(s) = Σ_j s_j P_j = U D Uᵀ with
// D = diag(s) and U the upper triangular matrix of ones, so S_km = Σ_{j≥max(k,m)} s_j.
// With T = U⁻¹U⁻ᵀ = tridiag(−1; 2, …, 2, 1; −1) (det T = 1),
//     λI − S = U (λT − D) Uᵀ,   det(λI − S) = det(λT − D),
// a tridiagonal pencil: S's characteristic polynomial and its inertia cost O(N) per λ, which
// makes the α bounds cheap and their rounding easy to account for (no eigensolver needed).
#pragma once

#include "model/types.hpp"

namespace ejtune {

/// S(s) as a matrix (tests, and for the gradient's eigenvector).
MatN structureMatrix(const VecN& s);

/// λ_max(S(s)), to a few ulps (Laguerre's iteration on det(λT − D) from an upper bound, which
/// converges monotonically to the largest root of a real-rooted polynomial). Not certified.
double structureLargestEigenvalue(const VecN& s);

/// Is tI − S(s) positive definite (λ_max(S(s)) < t)? Sylvester's law of inertia: iff tT − D is,
/// iff all pivots of its LDLᵀ recurrence are positive. Exact up to structureTestMargin.
bool structureBelow(const VecN& s, double t);

/// How far above t λ_max(S(s)) can be when structureBelow(s, t) passed in floating point.
double structureTestMargin(const VecN& s, double t);

/// A proven upper bound of λ_max(S(s)), rounding included: the estimate, raised until the pivot
/// test passes, plus the test's margin.
double certifiedStructureBound(const VecN& s);

}  // namespace ejtune
