// Limit cases of the elastic-joint plant (SPEC §1).
//
// (1) K → ∞: the springs lock, q = θ, and the reduced model becomes the rigid arm driven
//     through its rotors, (M(q) + B) q̈ + c(q, q̇) + g(q) = u. That rigid arm is integrated here
//     by its own Odeint loop (M, c, g are checked in the model tests); the elastic run must
//     approach it like 1/K.
// (2) n → ∞: the complete model's rotor coupling S = B/n and rotor inertia B/n² vanish, so it
//     tends to the reduced model like 1/n.
// Both start where the limits agree: at rest, with the spring already carrying the torque
// u − B q̈ that the rigid motion needs, so that the fast spring mode is barely excited.
#include <gtest/gtest.h>

#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/arm.hpp"
#include "tests/test_arms.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

Arm offAxisArm() { return test_arms::offAxis(); }

const Eigen::Vector3d kStart(0.4, -0.6, 0.9);

// A constant torque that holds the arm at kStart plus a push that sets it moving.
Eigen::VectorXd drivingTorque(const Arm& arm) {
  Eigen::VectorXd g(3);
  arm.rigid->gravity(kStart, g);
  return g + Eigen::Vector3d(15.0, -8.0, 3.0);
}

auto stepper() { return odeint::make_controlled(1e-12, 1e-12, odeint::runge_kutta_fehlberg78<State>()); }

// (M + B) q̈ + c + g = u, from rest at kStart, over [0, T]; returns q(T).
Eigen::VectorXd rigidRun(const Arm& arm, const Eigen::VectorXd& u, double T) {
  const auto& B = arm.drives.rotor_inertia;
  auto rhs = [&](const State& x, State& dx, double) {
    const Eigen::Map<const Eigen::VectorXd> q(x.data(), 3), qdot(x.data() + 3, 3);
    Eigen::MatrixXd M(3, 3);
    Eigen::VectorXd c(3), g(3);
    arm.rigid->massMatrix(q, M);
    arm.rigid->coriolis(q, qdot, c);
    arm.rigid->gravity(q, g);
    M.diagonal() += B;
    const Eigen::VectorXd qddot = M.llt().solve(u - c - g);
    for (int i = 0; i < 3; ++i) dx[i] = qdot[i], dx[3 + i] = qddot[i];
  };
  State x = {kStart[0], kStart[1], kStart[2], 0, 0, 0};
  odeint::integrate_adaptive(stepper(), rhs, x, 0.0, T, 1e-4);
  return Eigen::Map<const Eigen::VectorXd>(x.data(), 3);
}

// The elastic plant from rest at q = kStart, θ = q + K⁻¹(u − B q̈_rigid(0)); returns the state at T.
Eigen::VectorXd elasticRun(const Arm& arm, DriveModel model, const Eigen::VectorXd& u, double T) {
  const ElasticJointPlant plant(arm, model);
  Eigen::MatrixXd M(3, 3);
  Eigen::VectorXd g(3);
  arm.rigid->massMatrix(kStart, M);
  arm.rigid->gravity(kStart, g);
  M.diagonal() += arm.drives.rotor_inertia;
  const Eigen::VectorXd qddot0 = M.llt().solve(u - g);
  const Eigen::VectorXd spring0 = u - arm.drives.rotor_inertia.cwiseProduct(qddot0);
  State x(12, 0.0);
  for (int i = 0; i < 3; ++i) x[i] = kStart[i], x[3 + i] = kStart[i] + spring0[i] / arm.drives.stiffness[i];
  odeint::integrate_adaptive(
      stepper(), [&](const State& s, State& ds, double) { plant.derivatives(s.data(), u.data(), ds.data()); }, x,
      0.0, T, 1e-5);
  return Eigen::Map<const Eigen::VectorXd>(x.data(), 12);
}

TEST(PlantLimits, InfiniteStiffnessRecoversTheRigidArm) {
  const Arm base = offAxisArm();
  const Eigen::VectorXd u = drivingTorque(base);
  const double T = 1.0;
  const Eigen::VectorXd q_rigid = rigidRun(base, u, T);
  ASSERT_GT((q_rigid - kStart).norm(), 0.1) << "the arm must actually move";
  std::vector<double> gaps;
  for (double scale : {1e4, 1e5, 1e6}) {
    const Arm stiff = base.withStiffness(Eigen::Vector3d(1.0, 1.3, 0.8) * scale);
    const Eigen::VectorXd x = elasticRun(stiff, DriveModel::reduced, u, T);
    gaps.push_back((x.head(3) - q_rigid).cwiseAbs().maxCoeff());
    // The springs hardly deflect: q ≈ θ.
    EXPECT_LE((x.segment(3, 3) - x.head(3)).cwiseAbs().maxCoeff(), 2 * u.cwiseAbs().maxCoeff() / (0.8 * scale));
  }
  // O(1/K): every decade of stiffness takes a decade off the gap.
  EXPECT_NEAR(gaps[0] / gaps[1], 10.0, 3.0) << gaps[0] << " " << gaps[1];
  EXPECT_NEAR(gaps[1] / gaps[2], 10.0, 3.0) << gaps[1] << " " << gaps[2];
  EXPECT_LT(gaps[2], 1e-4);
}

TEST(PlantLimits, CompleteModelTendsToTheReducedOneAsTheReductionGrows) {
  Arm arm = offAxisArm();
  const Eigen::VectorXd u = drivingTorque(arm);
  const double T = 1.0;
  const Eigen::VectorXd reduced = elasticRun(arm, DriveModel::reduced, u, T);
  std::vector<double> gaps;
  for (double ratio : {10.0, 100.0, 1000.0}) {
    arm.drives.reduction = Eigen::Vector3d(1.0, 1.5, 2.0) * ratio;
    const Eigen::VectorXd complete = elasticRun(arm, DriveModel::complete, u, T);
    gaps.push_back((complete.head(6) - reduced.head(6)).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(gaps[0], 1e-4) << "with n = 10 the coupling must matter";
  // O(1/n), as S = B/n: every decade of reduction takes a decade off the gap.
  EXPECT_NEAR(gaps[0] / gaps[1], 10.0, 3.0) << gaps[0] << " " << gaps[1];
  EXPECT_NEAR(gaps[1] / gaps[2], 10.0, 3.0) << gaps[1] << " " << gaps[2];
  EXPECT_LT(gaps[2], 2e-3);
}

}  // namespace
}  // namespace ejtune
