// Gravity of planar arms (SPEC §1): U(q), g(q) = ∂U/∂q and ∂g/∂q, checked from outside the code.
//
// Oracles: (1) an independent point-mass sum U = g0 Σ m y written here from the geometry of
// SPEC §1 (joint positions, off-axis centres of mass, rotor masses riding at the joints);
// (2) central finite differences of U and of g; (3) closed forms for one link and for the seed
// arm straight up, where SPEC §1 gives α = 339.44.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "model/arm.hpp"
#include "tests/test_arms.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;

// U = g0 Σ_i (m_i y(com_i) + m_r,i y(o_i)), from the geometry alone (SPEC §1).
double pointMassPotential(const Arm& arm, const Eigen::VectorXd& q) {
  double phi = 0.0, joint_y = 0.0, U = 0.0;
  for (size_t i = 0; i < arm.links.size(); ++i) {
    const PlanarLink& L = arm.links[i];
    phi += q[i];
    U += arm.drives.rotor_mass[i] * joint_y;  // rotor i rides at joint i
    U += L.mass * (joint_y + L.com_along * std::sin(phi) + L.com_across * std::cos(phi));
    joint_y += L.length * std::sin(phi);
  }
  return arm.gravity * U;
}

Eigen::VectorXd randomConfiguration(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = angle(rng);
  return q;
}

// Size of the gravity torques: g0 Σ m (l + |com|), so tolerances are relative.
double torqueScale(const Arm& arm) {
  double s = 0.0;
  for (size_t i = 0; i < arm.links.size(); ++i)
    s += (arm.links[i].mass + arm.drives.rotor_mass[i]) * (arm.links[i].length + 1.0);
  return arm.gravity * s;
}

TEST(ModelGravity, PotentialIsThePointMassSumUpToAConstant) {
  std::mt19937 rng(11);
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    const double offset = arm.rigid->potential(Eigen::VectorXd::Zero(n)) -
                          pointMassPotential(arm, Eigen::VectorXd::Zero(n));
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomConfiguration(rng, n);
      EXPECT_NEAR(arm.rigid->potential(q) - pointMassPotential(arm, q), offset,
                  1e-12 * torqueScale(arm))
          << arm.name << " at q = " << q.transpose();
    }
  }
}

TEST(ModelGravity, GravityIsTheGradientOfThePotential) {
  std::mt19937 rng(12);
  const double h = 1e-5;
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomConfiguration(rng, n);
      Eigen::VectorXd g(n);
      arm.rigid->gravity(q, g);
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp[k] += h;
        qm[k] -= h;
        // Differences of the independent U, so that g is checked against the geometry itself.
        const double fd = (pointMassPotential(arm, qp) - pointMassPotential(arm, qm)) / (2 * h);
        EXPECT_NEAR(g[k], fd, 1e-7 * torqueScale(arm)) << arm.name << " k = " << k << " q = " << q.transpose();
        const double fd_code = (arm.rigid->potential(qp) - arm.rigid->potential(qm)) / (2 * h);
        EXPECT_NEAR(g[k], fd_code, 1e-7 * torqueScale(arm)) << arm.name;
      }
    }
  }
}

TEST(ModelGravity, GravityJacobianIsTheDerivativeOfGravityAndSymmetric) {
  std::mt19937 rng(13);
  const double h = 1e-5;
  for (const Arm& arm : test_arms::planarArms()) {
    const int n = arm.dof();
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = randomConfiguration(rng, n);
      Eigen::MatrixXd G(n, n);
      arm.rigid->gravityJacobian(q, G);
      for (int m = 0; m < n; ++m) {
        Eigen::VectorXd qp = q, qm = q, gp(n), gm(n);
        qp[m] += h;
        qm[m] -= h;
        arm.rigid->gravity(qp, gp);
        arm.rigid->gravity(qm, gm);
        const Eigen::VectorXd column = (gp - gm) / (2 * h);
        for (int k = 0; k < n; ++k)
          EXPECT_NEAR(G(k, m), column[k], 1e-7 * torqueScale(arm))
              << arm.name << " (" << k << "," << m << ") q = " << q.transpose();
      }
      EXPECT_LE((G - G.transpose()).cwiseAbs().maxCoeff(), 1e-12 * torqueScale(arm)) << arm.name;
    }
  }
}

// One link, centre of mass (a, b): U = g0 m (a sin q + b cos q), so
// g = g0 m (a cos q − b sin q) and ∂g/∂q = −g0 m (a sin q + b cos q).
TEST(ModelGravity, SingleLinkClosedForm) {
  const double m = 3.0, a = 0.4, b = -0.15, g0 = 9.81;
  Arm arm = makePlanarArm("pendulum", {{1.0, m, a, b, 0.2}}, g0, Eigen::VectorXd::Constant(1, 100.0),
                          Eigen::VectorXd::Ones(1));
  for (double q : {-3.0, -1.2, 0.0, 0.3, 1.0, 2.5}) {
    Eigen::VectorXd qv = Eigen::VectorXd::Constant(1, q), g(1);
    Eigen::MatrixXd G(1, 1);
    arm.rigid->gravity(qv, g);
    arm.rigid->gravityJacobian(qv, G);
    EXPECT_NEAR(g[0], g0 * m * (a * std::cos(q) - b * std::sin(q)), 1e-12);
    EXPECT_NEAR(G(0, 0), -g0 * m * (a * std::sin(q) + b * std::cos(q)), 1e-12);
  }
}

// SPEC §1: for the seed arm α = 339.44, attained straight up or straight down. Straight up
// (φ_i = π/2), ∂g/∂q_km = −g0 Σ_{j ≥ max(k,m)} A_j with A = (17.5, 8.75, 2.5) kg·m (A_j: the
// link's own first moment m_j l_j/2 plus l_j times the mass beyond it).
TEST(ModelGravity, SeedArmStraightUpAndDown) {
  const Arm arm = test_arms::seed();
  Eigen::Matrix3d expected;
  expected << 28.75, 11.25, 2.5, 11.25, 11.25, 2.5, 2.5, 2.5, 2.5;
  expected *= -9.81;
  Eigen::MatrixXd G(3, 3);
  arm.rigid->gravityJacobian(Eigen::Vector3d(kPi / 2, 0, 0), G);
  EXPECT_LE((G - expected).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> up(G);
  EXPECT_NEAR(up.eigenvalues().cwiseAbs().maxCoeff(), 339.44, 0.005);
  arm.rigid->gravityJacobian(Eigen::Vector3d(-kPi / 2, 0, 0), G);
  EXPECT_LE((G + expected).cwiseAbs().maxCoeff(), 1e-10);
  // Straight down or up the links exert no gravity torque at all.
  Eigen::VectorXd g(3);
  arm.rigid->gravity(Eigen::Vector3d(-kPi / 2, 0, 0), g);
  EXPECT_LE(g.cwiseAbs().maxCoeff(), 1e-12);
}

// Rotor masses ride at the joints (SPEC §1): a rotor mass at joint i weighs like a point mass
// at the end of link i−1, so moving a link's mass into the next joint's rotor changes nothing
// when the link's centre of mass was already at its end.
TEST(ModelGravity, RotorMassActsAsAPointMassAtTheJoint) {
  Arm with_rotor = makePlanarArm("rotor", {{1.0, 1e-9, 1.0, 0.0, 0.0}, {0.7, 2.0, 0.35, 0.0, 0.1}},
                                 9.81, Eigen::Vector2d(100, 100), Eigen::Vector2d::Ones());
  with_rotor.drives.rotor_mass = Eigen::Vector2d(5.0, 4.0);  // joint 1's rotor sits on the base
  rebuildPlanarModel(with_rotor);
  const Arm point = makePlanarArm("point", {{1.0, 4.0 + 1e-9, 1.0, 0.0, 0.0}, {0.7, 2.0, 0.35, 0.0, 0.1}},
                                  9.81, Eigen::Vector2d(100, 100), Eigen::Vector2d::Ones());
  std::mt19937 rng(14);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(rng, 2);
    Eigen::VectorXd g1(2), g2(2);
    with_rotor.rigid->gravity(q, g1);
    point.rigid->gravity(q, g2);
    EXPECT_LE((g1 - g2).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(with_rotor.rigid->potential(q), point.rigid->potential(q), 1e-12);
  }
}

}  // namespace
}  // namespace ejtune
