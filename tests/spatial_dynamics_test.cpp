// The spatial chain's dynamics against independent derivations: g against finite differences
// of U, ∂g/∂q against automatic differentiation of g, the third derivative against finite
// differences of ∂g/∂q, M against Newton–Euler with unit accelerations, c against the
// Christoffel symbols of finite-differenced M, and c + g from one pass against the parts.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "model/spatial_arm.hpp"
#include "model/spatial_dynamics.hpp"
#include "model/spatial_gravity.hpp"
#include "tests/spatial_test_chains.hpp"

namespace ejtune {
namespace {

using testing::randomChain;
using testing::randomConfiguration;
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>>;

class SpatialDynamics : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    n = GetParam();
    arm = std::make_unique<SpatialArm>(randomChain(n, 17u + n));
  }
  int n = 0;
  std::unique_ptr<SpatialArm> arm;
};

TEST_P(SpatialDynamics, GravityIsTheGradientOfThePotential) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    Eigen::VectorXd g(n);
    arm->gravity(q, g);
    const double h = 1e-6;
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (arm->potential(qp) - arm->potential(qm)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-6 * (1.0 + std::abs(fd))) << "k = " << k;
    }
  }
}

TEST_P(SpatialDynamics, GravityJacobianEqualsAutomaticDifferentiationOfGravity) {
  std::mt19937 rng(2);
  const SpatialChain& chain = arm->chain();
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    std::array<AD, kMaxDof> qa;
    for (int i = 0; i < n; ++i) qa[i] = AD(q[i], n, i);
    SpatialFrames<AD> f;
    computeFrames(chain, qa, f);
    GravityMoments<AD> m;
    computeGravityMoments(chain, f, m);
    std::array<AD, kMaxDof> g;
    spatialGravity(chain, m, g);
    Eigen::MatrixXd G(n, n);
    arm->gravityJacobian(q, G);
    EXPECT_LT((G - G.transpose()).norm(), 1e-12 * (1 + G.norm()));
    for (int k = 0; k < n; ++k)
      for (int l = 0; l < n; ++l) EXPECT_NEAR(G(k, l), g[k].derivatives()[l], 1e-10 * (1 + G.norm()));
  }
}

TEST_P(SpatialDynamics, ThirdDerivativeIsTheDerivativeOfTheJacobian) {
  std::mt19937 rng(3);
  const SpatialChain& chain = arm->chain();
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    SpatialFrames<double> f;
    computeFrames(chain, q, f);
    GravityMoments<double> m;
    computeGravityMoments(chain, f, m);
    const double h = 1e-5;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      Eigen::MatrixXd Gp(n, n), Gm(n, n);
      arm->gravityJacobian(qp, Gp);
      arm->gravityJacobian(qm, Gm);
      const Eigen::MatrixXd fd = (Gp - Gm) / (2 * h);
      for (int k = 0; k < n; ++k)
        for (int l = 0; l < n; ++l)
          EXPECT_NEAR(spatialGravityThirdDerivative(chain, f, m, j, k, l), fd(k, l), 1e-5 * (1 + fd.norm()));
    }
  }
}

TEST_P(SpatialDynamics, MassMatrixColumnsAreNewtonEulerTorquesOfUnitAccelerations) {
  std::mt19937 rng(4);
  const SpatialChain& chain = arm->chain();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    Eigen::MatrixXd M(n, n);
    arm->massMatrix(q, M);
    SpatialFrames<double> f;
    computeFrames(chain, q, f);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, k);
      Eigen::VectorXd tau(n);
      spatialInverseDynamics(chain, f, zero, &e, false, tau);
      EXPECT_LT((M.col(k) - tau).norm(), 1e-12 * (1 + M.norm()));
    }
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
  }
}

TEST_P(SpatialDynamics, CoriolisMatchesChristoffelSymbolsOfTheMassMatrix) {
  // c_k = Σ_ij (∂M_ki/∂q_j − ½ ∂M_ij/∂q_k) q̇_i q̇_j.
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    const Eigen::VectorXd qd = randomConfiguration(n, rng, 2.0);
    const double h = 1e-6;
    std::vector<Eigen::MatrixXd> dM(n, Eigen::MatrixXd(n, n));
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      Eigen::MatrixXd Mp(n, n), Mm(n, n);
      arm->massMatrix(qp, Mp);
      arm->massMatrix(qm, Mm);
      dM[j] = (Mp - Mm) / (2 * h);
    }
    Eigen::VectorXd expected = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < n; ++k)
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) expected[k] += (dM[j](k, i) - 0.5 * dM[k](i, j)) * qd[i] * qd[j];
    Eigen::VectorXd c(n);
    arm->coriolis(q, qd, c);
    EXPECT_LT((c - expected).norm(), 1e-6 * (1 + expected.norm()));
  }
}

TEST_P(SpatialDynamics, OnePassBiasEqualsCoriolisPlusGravity) {
  std::mt19937 rng(6);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(n, rng);
    const Eigen::VectorXd qd = randomConfiguration(n, rng, 2.0);
    Eigen::MatrixXd M(n, n), M1(n, n);
    Eigen::VectorXd bias(n), c(n), g(n);
    arm->massMatrixAndBias(q, qd, M, bias);
    arm->massMatrix(q, M1);
    arm->coriolis(q, qd, c);
    arm->gravity(q, g);  // closed form; the bias has it from Newton–Euler
    EXPECT_LT((M - M1).norm(), 1e-14 * M.norm());
    EXPECT_LT((bias - c - g).norm(), 1e-10 * (1 + bias.norm()));
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, SpatialDynamics, ::testing::Values(1, 2, 3, 7, 12));

TEST(SpatialChain, RejectsDegenerateDescriptions) {
  std::mt19937 rng(7);
  auto joints = testing::randomJoints(3, rng);
  joints[1].axis.setZero();
  EXPECT_THROW(SpatialChain::fromJointDescriptions(joints, 9.81), std::invalid_argument);
  EXPECT_THROW(SpatialChain::fromJointDescriptions({}, 9.81), std::invalid_argument);
  EXPECT_THROW(SpatialChain::fromJointDescriptions(testing::randomJoints(kMaxDof + 1, rng), 9.81),
               std::invalid_argument);
}

}  // namespace
}  // namespace ejtune
