// Inertia and Coriolis terms of planar arms (SPEC §1): M(q) and c(q, q̇), checked from outside.
//
// Oracles: (1) M = Σ m J_vᵀJ_v + Σ I 1_{≤i}1_{≤i}ᵀ with the point Jacobians J_v taken by finite
// differences of positions written here from the geometry; (2) the textbook closed form of the
// uniform 2R arm; (3) c against the Christoffel symbols of finite-differenced M, and the
// passivity identity q̇ᵀ(Ṁ q̇ − 2c) = 0; (4) the free rigid arm without gravity conserves its
// kinetic energy (a plain Odeint loop here).
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "model/arm.hpp"
#include "model/arm_file.hpp"
#include "tests/test_arms.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::VectorXd randomVector(std::mt19937& rng, int n, double half_width) {
  std::uniform_real_distribution<double> value(-half_width, half_width);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = value(rng);
  return v;
}

// Every moving point mass of the arm at q, with the link whose frame carries it: link i's centre
// of mass, and the rotor mass of joint i (i ≥ 2) at the end of link i−1.
struct PointMass {
  double mass;
  Eigen::Vector2d position;
};
std::vector<PointMass> pointMasses(const Arm& arm, const Eigen::VectorXd& q) {
  std::vector<PointMass> points;
  Eigen::Vector2d joint = Eigen::Vector2d::Zero();
  double phi = 0.0;
  for (size_t i = 0; i < arm.links.size(); ++i) {
    const PlanarLink& L = arm.links[i];
    phi += q[i];
    const Eigen::Vector2d e(std::cos(phi), std::sin(phi)), left(-std::sin(phi), std::cos(phi));
    points.push_back({arm.drives.rotor_mass[i], joint});
    points.push_back({L.mass, joint + L.com_along * e + L.com_across * left});
    joint += L.length * e;
  }
  return points;
}

// M(q) from finite-difference point Jacobians plus the rotational part (link i turns at
// φ̇_i = q̇_1 + … + q̇_i, SPEC §1).
Eigen::MatrixXd referenceMassMatrix(const Arm& arm, const Eigen::VectorXd& q) {
  const int n = arm.dof();
  const double h = 1e-6;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  const size_t count = pointMasses(arm, q).size();
  std::vector<Eigen::MatrixXd> jacobians(count, Eigen::MatrixXd(2, n));
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const auto plus = pointMasses(arm, qp), minus = pointMasses(arm, qm);
    for (size_t p = 0; p < count; ++p) jacobians[p].col(k) = (plus[p].position - minus[p].position) / (2 * h);
  }
  const auto points = pointMasses(arm, q);
  for (size_t p = 0; p < count; ++p) M += points[p].mass * jacobians[p].transpose() * jacobians[p];
  for (int i = 0; i < n; ++i) {
    const Eigen::VectorXd ones = (Eigen::VectorXd::LinSpaced(n, 0, n - 1).array() <= i).cast<double>();
    M += arm.links[i].inertia * ones * ones.transpose();
  }
  return M;
}

Eigen::MatrixXd massMatrix(const Arm& arm, const Eigen::VectorXd& q) {
  Eigen::MatrixXd M(arm.dof(), arm.dof());
  arm.rigid->massMatrix(q, M);
  return M;
}

Eigen::VectorXd coriolis(const Arm& arm, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  Eigen::VectorXd c(arm.dof());
  arm.rigid->coriolis(q, qdot, c);
  return c;
}

TEST(ModelInertia, MassMatrixMatchesFiniteDifferencePointJacobians) {
  std::mt19937 rng(21);
  for (const Arm& arm : test_arms::planarArms()) {
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::VectorXd q = randomVector(rng, arm.dof(), kPi);
      const Eigen::MatrixXd M = massMatrix(arm, q), expected = referenceMassMatrix(arm, q);
      EXPECT_LE((M - expected).cwiseAbs().maxCoeff(), 1e-7 * expected.norm())
          << arm.name << " at q = " << q.transpose() << "\nM =\n" << M << "\nexpected =\n" << expected;
    }
  }
}

TEST(ModelInertia, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(22);
  for (const Arm& arm : test_arms::planarArms()) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::MatrixXd M = massMatrix(arm, randomVector(rng, arm.dof(), kPi));
      EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * M.norm()) << arm.name;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-6 * M.norm()) << arm.name;
    }
  }
}

// Uniform 2R (a_i = l_i/2, I_i = m_i l_i²/12): the textbook
//   M11 = I1 + I2 + m1 a1² + m2 (l1² + a2² + 2 l1 a2 cos q2),  M12 = I2 + m2 (a2² + l1 a2 cos q2),
//   M22 = I2 + m2 a2²,  c = m2 l1 a2 sin q2 (−2 q̇1 q̇2 − q̇2², q̇1²).
TEST(ModelInertia, TwoLinkClosedForm) {
  const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-2r.yaml");
  ASSERT_EQ(arm.dof(), 2);
  const double l1 = arm.links[0].length, m1 = arm.links[0].mass, m2 = arm.links[1].mass;
  const double a1 = l1 / 2, a2 = arm.links[1].length / 2;
  const double I1 = m1 * l1 * l1 / 12, I2 = m2 * 4 * a2 * a2 / 12;
  std::mt19937 rng(23);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomVector(rng, 2, kPi), qdot = randomVector(rng, 2, 3.0);
    const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    Eigen::Matrix2d expected;
    expected(0, 0) = I1 + I2 + m1 * a1 * a1 + m2 * (l1 * l1 + a2 * a2 + 2 * l1 * a2 * c2);
    expected(0, 1) = expected(1, 0) = I2 + m2 * (a2 * a2 + l1 * a2 * c2);
    expected(1, 1) = I2 + m2 * a2 * a2;
    EXPECT_LE((massMatrix(arm, q) - expected).cwiseAbs().maxCoeff(), 1e-12);
    const double h = m2 * l1 * a2 * s2;
    const Eigen::Vector2d c_expected(h * (-2 * qdot[0] * qdot[1] - qdot[1] * qdot[1]), h * qdot[0] * qdot[0]);
    EXPECT_LE((coriolis(arm, q, qdot) - c_expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// c_k = Σ_ij (∂M_kj/∂q_i − ½ ∂M_ij/∂q_k) q̇_i q̇_j: Christoffel symbols of the first kind.
TEST(ModelInertia, CoriolisMatchesChristoffelSymbolsOfTheMassMatrix) {
  std::mt19937 rng(24);
  const double h = 1e-6;
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::VectorXd q = randomVector(rng, n, kPi), qdot = randomVector(rng, n, 3.0);
      std::vector<Eigen::MatrixXd> dM(n);  // dM[i] = ∂M/∂q_i
      for (int i = 0; i < n; ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        dM[i] = (massMatrix(arm, qp) - massMatrix(arm, qm)) / (2 * h);
      }
      Eigen::VectorXd expected = Eigen::VectorXd::Zero(n);
      for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) expected[k] += (dM[i](k, j) - 0.5 * dM[k](i, j)) * qdot[i] * qdot[j];
      const Eigen::VectorXd c = coriolis(arm, q, qdot);
      EXPECT_LE((c - expected).cwiseAbs().maxCoeff(), 1e-6 * (1.0 + expected.norm()))
          << arm.name << "\nc = " << c.transpose() << "\nexpected = " << expected.transpose();
    }
  }
}

// Ṁ − 2C skew-symmetric ⇔ q̇ᵀ(Ṁ q̇ − 2 c(q, q̇)) = 0, with Ṁ = d/dt M(q + t q̇) by differences.
TEST(ModelInertia, PassivityIdentity) {
  std::mt19937 rng(25);
  const double h = 1e-6;
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomVector(rng, n, kPi), qdot = randomVector(rng, n, 3.0);
      const Eigen::MatrixXd Mdot = (massMatrix(arm, q + h * qdot) - massMatrix(arm, q - h * qdot)) / (2 * h);
      const double power = qdot.dot(Mdot * qdot - 2.0 * coriolis(arm, q, qdot));
      const double scale = qdot.cwiseAbs().dot(Mdot.cwiseAbs() * qdot.cwiseAbs()) + 1.0;
      EXPECT_LE(std::abs(power), 1e-6 * scale) << arm.name << " q = " << q.transpose();
    }
  }
}

// c is quadratic in q̇: c(q, 0) = 0 and c(q, s q̇) = s² c(q, q̇).
TEST(ModelInertia, CoriolisIsQuadraticInTheRates) {
  std::mt19937 rng(26);
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    const Eigen::VectorXd q = randomVector(rng, n, kPi), qdot = randomVector(rng, n, 2.0);
    EXPECT_LE(coriolis(arm, q, Eigen::VectorXd::Zero(n)).cwiseAbs().maxCoeff(), 0.0);
    const Eigen::VectorXd c = coriolis(arm, q, qdot);
    EXPECT_LE((coriolis(arm, q, -2.5 * qdot) - 6.25 * c).cwiseAbs().maxCoeff(), 1e-12 * (1 + c.norm()));
  }
}

// With g0 = 0 the free rigid arm M q̈ + c = 0 conserves ½ q̇ᵀ M q̇. Integrated here with Odeint.
TEST(ModelInertia, FreeRigidArmConservesKineticEnergy) {
  namespace odeint = boost::numeric::odeint;
  for (Arm arm : test_arms::planarArms()) {
    arm.gravity = 0.0;
    rebuildPlanarModel(arm);
    const int n = arm.dof();
    using State = std::vector<double>;
    auto rhs = [&](const State& x, State& dx, double) {
      const Eigen::Map<const Eigen::VectorXd> q(x.data(), n), qdot(x.data() + n, n);
      const Eigen::VectorXd qddot = massMatrix(arm, q).llt().solve(-coriolis(arm, q, qdot));
      for (int i = 0; i < n; ++i) dx[i] = qdot[i], dx[n + i] = qddot[i];
    };
    State x(2 * n);
    std::mt19937 rng(27);
    const Eigen::VectorXd q0 = randomVector(rng, n, kPi), v0 = randomVector(rng, n, 3.0);
    for (int i = 0; i < n; ++i) x[i] = q0[i], x[n + i] = v0[i];
    const double T0 = arm.rigid->kineticEnergy(q0, v0);
    double worst = 0.0;
    odeint::integrate_adaptive(
        odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_fehlberg78<State>()), rhs, x, 0.0, 2.0, 1e-3,
        [&](const State& s, double) {
          const Eigen::Map<const Eigen::VectorXd> q(s.data(), n), qdot(s.data() + n, n);
          worst = std::max(worst, std::abs(arm.rigid->kineticEnergy(q, qdot) - T0) / T0);
        });
    EXPECT_LE(worst, 1e-8) << arm.name;
  }
}

// A rotor mass is a point mass at its joint with no inertia of its own (SPEC §1): the same
// mass as a link's point mass placed at the link's end gives the same M.
TEST(ModelInertia, RotorMassActsAsAPointMassAtTheJoint) {
  Arm with_rotor = makePlanarArm("rotor", {{1.0, 1e-9, 1.0, 0.0, 0.0}, {0.7, 2.0, 0.35, 0.0, 0.1}},
                                 9.81, Eigen::Vector2d(100, 100), Eigen::Vector2d::Ones());
  with_rotor.drives.rotor_mass = Eigen::Vector2d(5.0, 4.0);
  rebuildPlanarModel(with_rotor);
  const Arm point = makePlanarArm("point", {{1.0, 4.0 + 1e-9, 1.0, 0.0, 0.0}, {0.7, 2.0, 0.35, 0.0, 0.1}},
                                  9.81, Eigen::Vector2d(100, 100), Eigen::Vector2d::Ones());
  std::mt19937 rng(28);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomVector(rng, 2, kPi), qdot = randomVector(rng, 2, 3.0);
    EXPECT_LE((massMatrix(with_rotor, q) - massMatrix(point, q)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((coriolis(with_rotor, q, qdot) - coriolis(point, q, qdot)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace ejtune
