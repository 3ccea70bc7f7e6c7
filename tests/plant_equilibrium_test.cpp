// Rest under a constant motor torque (SPEC §1): with q̇ = θ̇ = 0 the link equation reads
// g(q) + K(q − θ) = 0 and the motor equation K(θ − q) = u, so at rest g(q) = u and
// θ = q + K⁻¹u. Checked two ways: (1) the plant's rates vanish at such a state (both models),
// (2) a dissipative arm released elsewhere settles exactly there — the rest point found by a
// Newton solve of g(q) = u written in this test, the motion by a plain Odeint loop. The rest
// point is stable where ∂g/∂q is positive definite (the potential U + ½δᵀKδ − uᵀθ has a
// minimum), i.e. around hanging down, which is where the test releases the arm.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "model/arm.hpp"
#include "tests/test_arms.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
constexpr double kPi = std::numbers::pi;

Arm seedArm() { return test_arms::seed(); }

Arm offAxisArm() { return test_arms::offAxis(Eigen::Vector3d(5.0, 8.0, 10.0)); }

Eigen::VectorXd gravity(const Arm& arm, const Eigen::VectorXd& q) {
  Eigen::VectorXd g(arm.dof());
  arm.rigid->gravity(q, g);
  return g;
}

// Newton on g(q) = u from `start` (∂g/∂q is checked against differences in model_gravity_test).
Eigen::VectorXd solveRest(const Arm& arm, const Eigen::VectorXd& u, Eigen::VectorXd q) {
  Eigen::MatrixXd G(arm.dof(), arm.dof());
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Eigen::VectorXd residual = gravity(arm, q) - u;
    if (residual.norm() < 1e-12 * (1 + u.norm())) return q;
    arm.rigid->gravityJacobian(q, G);
    q -= G.lu().solve(residual);
  }
  ADD_FAILURE() << "Newton did not converge";
  return q;
}

TEST(PlantEquilibrium, RatesVanishAtRestUnderTheHoldingTorque) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const Arm& arm : {seedArm(), offAxisArm()}) {
    for (DriveModel model : {DriveModel::reduced, DriveModel::complete}) {
      const ElasticJointPlant plant(arm, model);
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::Vector3d q(angle(rng), angle(rng), angle(rng));
        const Eigen::VectorXd u = gravity(arm, q);
        Eigen::VectorXd x = Eigen::VectorXd::Zero(12), dx(12);
        x.head(3) = q;
        x.segment(3, 3) = q + u.cwiseQuotient(arm.drives.stiffness);
        plant.derivatives(x.data(), u.data(), dx.data());
        EXPECT_LE(dx.cwiseAbs().maxCoeff(), 1e-9) << arm.name << " q = " << q.transpose();
        // Any other motor position is not a rest state: the springs then push.
        x[3] += 1e-3;
        plant.derivatives(x.data(), u.data(), dx.data());
        EXPECT_GT(dx.tail(6).cwiseAbs().maxCoeff(), 1e-3) << arm.name;
      }
    }
  }
}

TEST(PlantEquilibrium, DissipativeArmSettlesWhereGravityMeetsTheSpring) {
  // Enough dissipation to settle within the run, not so much that the arm creeps (overdamped).
  Arm seed = seedArm(), offaxis = offAxisArm();
  seed.drives.damping = Eigen::Vector3d(20, 20, 10);
  seed.drives.link_friction = Eigen::Vector3d(60, 40, 20);
  seed.drives.motor_friction = Eigen::Vector3d(5, 5, 5);
  offaxis.drives.damping = Eigen::Vector3d(12, 12, 6);
  offaxis.drives.link_friction = Eigen::Vector3d(24, 12, 3);
  offaxis.drives.motor_friction = Eigen::Vector3d(3, 3, 3);
  for (const Arm& arm : {seed, offaxis}) {
    // Hanging down, pushed sideways by a constant torque; released from rest elsewhere.
    const Eigen::VectorXd u = Eigen::Vector3d(25.0, -10.0, 4.0);
    const Eigen::VectorXd q_rest = solveRest(arm, u, Eigen::Vector3d(-kPi / 2, 0, 0));
    Eigen::MatrixXd G(3, 3);
    arm.rigid->gravityJacobian(q_rest, G);
    ASSERT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G).eigenvalues().minCoeff(), 0.0)
        << "the chosen rest point must be stable";
    for (DriveModel model : {DriveModel::reduced, DriveModel::complete}) {
      const ElasticJointPlant plant(arm, model);
      State x(12, 0.0);
      const Eigen::Vector3d q0 = q_rest + Eigen::Vector3d(0.25, -0.2, 0.3);
      for (int i = 0; i < 3; ++i) x[i] = x[3 + i] = q0[i];
      odeint::integrate_adaptive(
          odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_fehlberg78<State>()),
          [&](const State& s, State& ds, double) { plant.derivatives(s.data(), u.data(), ds.data()); }, x, 0.0,
          40.0, 1e-4);
      const Eigen::Map<const Eigen::VectorXd> q(x.data(), 3), theta(x.data() + 3, 3), rates(x.data() + 6, 6);
      EXPECT_LE(rates.cwiseAbs().maxCoeff(), 1e-8) << arm.name << ": not at rest";
      EXPECT_LE((q - q_rest).cwiseAbs().maxCoeff(), 1e-8) << arm.name << " q = " << q.transpose();
      // g(q) + K(q − θ) = 0 and K(θ − q) = u at the rest state reached.
      const Eigen::VectorXd spring = arm.drives.stiffness.cwiseProduct(theta - q);
      EXPECT_LE((gravity(arm, q) - spring).cwiseAbs().maxCoeff(), 1e-6) << arm.name;
      EXPECT_LE((spring - u).cwiseAbs().maxCoeff(), 1e-6) << arm.name;
    }
  }
}

}  // namespace
}  // namespace ejtune
