// x = A⁻¹ b for a symmetric positive definite A (the inertia of the equations of motion).
// For the sizes of real arms (n ≤ 8) this is a Cholesky factorization A = L Lᵀ and two
// triangular substitutions over compile-time sizes, which the compiler unrolls completely.
// Eigen's LLT is the right tool beyond that, but for tiny matrices it runs its generic blocked
// loops even at fixed size (perf on the seed 3R: factorization and solves took 35 % of the
// right-hand side, issue 2). Larger sizes go to Eigen. tests/spd_solve_test.cpp checks both
// against A x = b.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

namespace ejtune {

namespace detail {

// Cholesky–Crout, column by column: L_jj = √(A_jj − Σ_{k<j} L_jk²),
// L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj for i > j; then L y = b and Lᵀ x = y (in place).
template <int S, class Mat, class Vec, class Out>
void choleskySolveFixed(const Mat& A, const Vec& b, Out&& x) {
  // Locals only (no aliasing with A, b or x), and 1/L_jj once: square roots and divisions are
  // the long-latency steps of this dependency chain.
  double L[S][S], inverse[S];
  for (int j = 0; j < S; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= L[j][k] * L[j][k];
    inverse[j] = 1.0 / std::sqrt(d);
    for (int i = j + 1; i < S; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= L[i][k] * L[j][k];
      L[i][j] = v * inverse[j];
    }
  }
  double y[S];
  for (int i = 0; i < S; ++i) {
    double v = b[i];
    for (int k = 0; k < i; ++k) v -= L[i][k] * y[k];
    y[i] = v * inverse[i];
  }
  for (int i = S - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k < S; ++k) v -= L[k][i] * y[k];
    y[i] = v * inverse[i];
  }
  for (int i = 0; i < S; ++i) x[i] = y[i];
}

}  // namespace detail

/// `A` square, `b` and `x` vectors of its size (Eigen expressions; only A's lower triangle is read).
template <class Mat, class Vec, class Out>
void spdSolve(const Mat& A, const Vec& b, Out&& x) {
  switch (A.rows()) {
    case 1: x[0] = b[0] / A(0, 0); return;
    case 2: detail::choleskySolveFixed<2>(A, b, x); return;
    case 3: detail::choleskySolveFixed<3>(A, b, x); return;
    case 4: detail::choleskySolveFixed<4>(A, b, x); return;
    case 5: detail::choleskySolveFixed<5>(A, b, x); return;
    case 6: detail::choleskySolveFixed<6>(A, b, x); return;
    case 7: detail::choleskySolveFixed<7>(A, b, x); return;
    case 8: detail::choleskySolveFixed<8>(A, b, x); return;
    default: {
      using Dense = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, Mat::MaxRowsAtCompileTime,
                                  Mat::MaxColsAtCompileTime>;
      x = Eigen::LLT<Dense>(A).solve(b);
    }
  }
}

}  // namespace ejtune
