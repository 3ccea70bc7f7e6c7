// The small-size SPD solve of the equations of motion (model/spd_solve.hpp): on random SPD
// matrices of every size it dispatches (1–8, and Eigen's LLT beyond), x solves A x = b to
// rounding, measured by the residual against ‖A‖‖x‖ — an outside check, not a comparison with
// the same algorithm.
#include <gtest/gtest.h>

#include <random>

#include "model/spd_solve.hpp"
#include "model/types.hpp"

namespace ejtune {
namespace {

TEST(SpdSolve, SolvesRandomSpdSystemsOfEverySize) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int n = 1; n <= 12; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd R(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) R(i, j) = uniform(rng);
      // A = RᵀR + shift·I, with shifts that give condition numbers up to about 1e6.
      const double shift = std::pow(10.0, -trial % 6);
      const MatN A = R.transpose() * R + shift * Eigen::MatrixXd::Identity(n, n);
      VecN b(n);
      for (int i = 0; i < n; ++i) b[i] = uniform(rng);
      VecN x(n);
      spdSolve(A, b, x);
      const double residual = (A * x - b).norm();
      const double scale = A.norm() * x.norm() + b.norm();
      EXPECT_LT(residual, 64 * n * std::numeric_limits<double>::epsilon() * scale)
          << "n = " << n << ", shift " << shift;
    }
  }
}

TEST(SpdSolve, WritesIntoASegmentOfALongerVector) {
  // The plant writes q̈ into a block of its output: only that block may change.
  Eigen::Matrix3d A;
  A << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  const Eigen::Vector3d b(1, 2, 3);
  Eigen::VectorXd out = Eigen::VectorXd::Constant(7, -5.0);
  spdSolve(A, b, out.segment(2, 3));
  // Closed form by Cramer's rule: det A = 4(6 − 1) − 1(2 − 0) = 18.
  EXPECT_NEAR(out[2], (1 * 5 - 1 * (2 * 2 - 3 * 1) + 0) / 18.0, 1e-15);
  EXPECT_NEAR((A * out.segment(2, 3) - b).norm(), 0.0, 1e-14);
  for (int i : {0, 1, 5, 6}) EXPECT_EQ(out[i], -5.0);
}

}  // namespace
}  // namespace ejtune
