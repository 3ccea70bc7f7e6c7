#include "analysis/alpha_structure.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace ejtune {

MatN structureMatrix(const VecN& s) {
  const int n = static_cast<int>(s.size());
  MatN S(n, n);
  double tail = 0.0;
  for (int k = n - 1; k >= 0; --k) {
    S(k, k) = (tail += s[k]);
    for (int m = k + 1; m < n; ++m) S(k, m) = S(m, k) = S(m, m);
  }
  return S;
}

namespace {

// Gershgorin: λ_max(S) ≤ max_k Σ_m |S_km|, with S_km = τ_{max(k,m)}, τ_i = Σ_{j≥i} s_j:
// row k sums to (k+1)|τ_k| + Σ_{m>k} |τ_m|.
double gershgorinUpper(const VecN& s) {
  const int n = static_cast<int>(s.size());
  VecN tau(n);
  double tail = 0.0;
  for (int i = n - 1; i >= 0; --i) tau[i] = (tail += s[i]);
  double beyond = 0.0, best = 0.0;  // Σ_{m>k} |τ_m|
  for (int k = n - 1; k >= 0; --k) {
    best = std::max(best, (k + 1) * std::abs(tau[k]) + beyond);
    beyond += std::abs(tau[k]);
  }
  return best;
}

// p(λ) = det(λT − D) and its first two derivatives, by the three-term recurrence of the leading
// principal minors: p_k = a_k p_{k−1} − λ² p_{k−2}, a_k = c_k λ − s_k, c_k = 2 (1 for the last).
void characteristic(const VecN& s, double lambda, double& p, double& dp, double& ddp) {
  const int n = static_cast<int>(s.size());
  double p2 = 0.0, dp2 = 0.0, ddp2 = 0.0;  // k − 2
  double p1 = 1.0, dp1 = 0.0, ddp1 = 0.0;  // k − 1
  for (int k = 0; k < n; ++k) {
    const double c = k + 1 < n ? 2.0 : 1.0;
    const double a = c * lambda - s[k];
    const double l2 = k == 0 ? 0.0 : lambda * lambda;  // no sub-diagonal before row 0
    const double dl2 = k == 0 ? 0.0 : 2.0 * lambda;
    const double ddl2 = k == 0 ? 0.0 : 2.0;
    const double p0 = a * p1 - l2 * p2;
    const double dp0 = c * p1 + a * dp1 - dl2 * p2 - l2 * dp2;
    const double ddp0 = 2.0 * c * dp1 + a * ddp1 - ddl2 * p2 - 2.0 * dl2 * dp2 - l2 * ddp2;
    p2 = p1, dp2 = dp1, ddp2 = ddp1;
    p1 = p0, dp1 = dp0, ddp1 = ddp0;
  }
  p = p1, dp = dp1, ddp = ddp1;
}

}  // namespace

double structureLargestEigenvalue(const VecN& s) {
  const int n = static_cast<int>(s.size());
  if (n == 1) return s[0];
  // From above the largest root, Laguerre's step
  //   λ ← λ − n p / (p' + √((n−1)((n−1)p'² − n p p'')))
  // decreases monotonically to it (cubically for a simple root) for real-rooted polynomials.
  const double upper = gershgorinUpper(s);
  double lambda = upper * (1.0 + 4.0 * DBL_EPSILON) + DBL_MIN;
  // Converged when the step is at the rounding level of the matrix (not of λ, which may be ~0).
  const double resolution = 2.0 * DBL_EPSILON * upper;
  for (int iteration = 0; iteration < 100; ++iteration) {
    double p, dp, ddp;
    characteristic(s, lambda, p, dp, ddp);
    if (p == 0.0) break;
    const double discriminant = std::max(0.0, (n - 1) * ((n - 1) * dp * dp - n * p * ddp));
    const double denominator = dp + std::copysign(std::sqrt(discriminant), dp);
    if (denominator == 0.0) break;
    const double step = n * p / denominator;
    if (!(step > 0.0)) break;  // rounding: at the root, or below it
    lambda -= step;
    if (step <= resolution) break;
  }
  return lambda;
}

bool structureBelow(const VecN& s, double t) {
  const int n = static_cast<int>(s.size());
  double pivot = 0.0;
  for (int k = 0; k < n; ++k) {
    const double diagonal = (k + 1 < n ? 2.0 * t : t) - s[k];
    pivot = k == 0 ? diagonal : diagonal - t * t / pivot;
    if (!(pivot > 0.0)) return false;
  }
  return true;
}

// Rounding of structureBelow: each computed pivot, divided by its last rounding factor, is the
// exact pivot of a tridiagonal whose diagonal entries moved by ≤ u|a_k| and whose off-diagonals
// (−t) moved by ≤ 2u|t| (the Sturm-sequence argument of Kahan, Demmel, Applied Numerical Linear
// Algebra, §5.3.4). So the test is exact for tT − D + E with ‖E‖₂ ≤ u(6|t| + max|s|); passing it
// gives tI − S ≻ −‖E‖ U Uᵀ ⪰ −‖E‖ ‖U‖_F² I, ‖U‖_F² = N(N+1)/2: λ_max(S) < t + ‖E‖ N(N+1)/2.
// The margin is eight times that (u = DBL_EPSILON/2).
double structureTestMargin(const VecN& s, double t) {
  const int n = static_cast<int>(s.size());
  return 4.0 * DBL_EPSILON * (6.0 * std::abs(t) + s.cwiseAbs().maxCoeff()) * 0.5 * n * (n + 1);
}

double certifiedStructureBound(const VecN& s) {
  double t = structureLargestEigenvalue(s);
  const double scale = std::max(std::abs(t), s.cwiseAbs().maxCoeff()) + DBL_MIN;
  double nudge = 4.0 * DBL_EPSILON * scale;
  for (int attempt = 0; !structureBelow(s, t); ++attempt, nudge *= 2.0) {
    if (attempt == 200 || !std::isfinite(t)) return HUGE_VAL;  // non-finite input: no bound
    t += nudge;
  }
  return t + structureTestMargin(s, t);
}

}  // namespace ejtune
