// The closed loop linearized at q_d and the finite-dwell iteration map built on it (stage 1's
// surrogate). Oracles: the 1-link linearization written out by hand, the infinite-dwell map of
// analysis/static_map (ρ_local, independent code) as the dwell grows, and the full simulator on a
// weak-gravity arm, where the motion stays in the linear regime, with and without a ramp.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "analysis/static_map.hpp"
#include "model/arm_file.hpp"
#include "tuner/dwell_map.hpp"
#include "analysis/linearization.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// One uniform-ish link in the vertical plane: g(q) = m g0 a cos q (q from the horizontal), so
// ∂g/∂q = −m g0 a sin q and the link inertia about the joint is I_c + m a².
TEST(Linearization, OneLinkMatchesTheHandLinearization) {
  const double m = 3.0, a = 0.4, Ic = 0.2, g0 = 9.81, K = 800.0, B = 0.5, qd = 0.7;
  const Arm arm = makePlanarArm("one", {PlanarLink{1.0, m, a, 0.0, Ic}}, g0, VectorXd::Constant(1, K),
                                VectorXd::Constant(1, B));
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const LinearizedPlant linear = linearizePlant(plant, VectorXd::Constant(1, qd));
  const double kp = 350.0, kd = 30.0, I = Ic + m * a * a, G = -m * g0 * a * std::sin(qd);
  const MatrixXd A = closedLoopMatrix(linear, VectorXd::Constant(1, kp), VectorXd::Constant(1, kd));
  MatrixXd expected(4, 4);
  expected << 0, 0, 1, 0,                    //
      0, 0, 0, 1,                            //
      -(G + K) / I, K / I, 0, 0,             // I δq̈ = −G δq − K (δq − δθ)
      K / B, -(K + kp) / B, 0, -kd / B;      // B δθ̈ = −K_P' δθ − K_D δθ̇ − K (δθ − δq)
  EXPECT_LT((A - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff()) << A;
  EXPECT_NEAR(linear.input_jacobian(3, 0), 1.0 / B, 1e-9);
  EXPECT_NEAR(linear.input_jacobian.topRows(3).cwiseAbs().maxCoeff(), 0.0, 1e-9);

  // The slowest mode is the eigenvalue with the largest real part of the hand matrix.
  const ClosedLoopModes modes = closedLoopModes(A);
  const Eigen::VectorXcd lambda = expected.eigenvalues();
  double slowest = -1e300;
  for (int i = 0; i < 4; ++i) slowest = std::max(slowest, lambda[i].real());
  EXPECT_NEAR(modes.decay_rate, -slowest, 1e-6);
  EXPECT_NEAR(modes.settlingTime(0.02), std::log(50.0) / -slowest, 1e-6);
}

struct SeedCase {
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(Eigen::Vector3d(2100, 4500, 1500));
  VectorXd qd = Eigen::Vector3d(M_PI / 4, 0.0, M_PI / 2);
};

// As the dwell grows, every transient dies out within an iteration and the finite-dwell map
// becomes the infinite-dwell map: its spectral radius tends to ρ_local (SPEC §4).
TEST(DwellMap, LongDwellGivesRhoLocal) {
  const SeedCase c;
  const ElasticJointPlant plant(c.arm, DriveModel::reduced);
  const LinearizedPlant linear = linearizePlant(plant, c.qd);
  for (const auto& [kp_over_beta, kd] : {std::pair{1600.0, 400.0}, std::pair{5000.0, 250.0}, std::pair{900.0, 600.0}}) {
    const VectorXd kpv = VectorXd::Constant(3, kp_over_beta), kdv = VectorXd::Constant(3, kd);
    const double rho_local = rhoLocal(c.arm, {kpv, kdv, 1.0}, c.qd);
    EXPECT_NEAR(dwellSpectralRadius(linear, kpv, kdv, 200.0, 0.0), rho_local, 1e-6 * std::max(1.0, rho_local));
    // A ramp that ends long before the update changes nothing at the end of the iteration.
    EXPECT_NEAR(dwellSpectralRadius(linear, kpv, kdv, 200.0, 1.5), rho_local, 1e-6 * std::max(1.0, rho_local));
  }
}

// With g0 scaled down 1000×, the first iteration's sag and every later error stay ~1e-4 rad: the
// full nonlinear simulator then follows the linearized map, iteration by iteration.
void compareWithSimulation(double period, double ramp) {
  SeedCase c;
  c.arm.gravity = 9.81e-3;
  rebuildPlanarModel(c.arm);
  const ElasticJointPlant plant(c.arm, DriveModel::reduced);
  const LinearizedPlant linear = linearizePlant(plant, c.qd);
  const VectorXd kpv = VectorXd::Constant(3, 1600.0), kdv = VectorXd::Constant(3, 400.0);
  const MatrixXd M = dwellIterationMap(linear, kpv, kdv, period, ramp);

  const VectorXd q0 = c.qd + Eigen::Vector3d(2e-4, -3e-4, 1e-4);
  const VectorXd x0 = plant.restingState(q0), x_star = plant.restingState(c.qd);
  VectorXd g(3);
  c.arm.rigid->gravity(c.qd, g);
  VectorXd z(18);
  z << x0 - x_star, -g, c.qd - x_star.segment(3, 3);  // u_0 = 0, θ_{d,0} = q_d

  IterativeController controller({kpv, kdv, 1.0}, c.qd, ramp);
  SimulationOptions options;
  options.trigger.period = period;
  options.duration = 6 * period + 1e-6;
  const SimulationResult r = simulate(plant, controller, x0, c.qd, options);
  ASSERT_GE(r.updates.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    z = M * z;
    const VectorXd linear_q = z.head(3), simulated_q = r.updates[k].q - c.qd;
    const VectorXd linear_u = z.segment(12, 3) + g, simulated_u = r.updates[k].u;
    // Second-order terms are ~(1e-4)² against 1e-4, the integrator good to ~1e-9: 1e-4 relative.
    EXPECT_LT((linear_q - simulated_q).cwiseAbs().maxCoeff(), 1e-4 * simulated_q.cwiseAbs().maxCoeff() + 2e-9)
        << "update " << k + 1 << ": linear " << linear_q.transpose() << ", simulated " << simulated_q.transpose();
    EXPECT_LT((linear_u - simulated_u).cwiseAbs().maxCoeff(), 1e-4 * g.cwiseAbs().maxCoeff())
        << "update " << k + 1;
  }
}

TEST(DwellMap, FollowsTheSimulatorWithSteps) { compareWithSimulation(1.5, 0.0); }
TEST(DwellMap, FollowsTheSimulatorWithARamp) { compareWithSimulation(2.5, 1.2); }
TEST(DwellMap, FollowsTheSimulatorWhenTheRampOutlastsTheDwell) { compareWithSimulation(0.8, 1.2); }

// T = 1 s with these gains: an update that comes while the link mode swings makes the iteration
// nearly neutral (ρ_T ≈ 1) although ρ_local ≈ 0.34 — what the simulator shows as a run that has
// not converged after 60 s, while T = 1.5 s converges within 12 s.
TEST(DwellMap, SeesTheSlowPeriodThatRhoLocalMisses) {
  const SeedCase c;
  const ElasticJointPlant plant(c.arm, DriveModel::reduced);
  const LinearizedPlant linear = linearizePlant(plant, c.qd);
  const VectorXd kpv = VectorXd::Constant(3, 1600.0), kdv = VectorXd::Constant(3, 400.0);
  const double rho_local = rhoLocal(c.arm, {kpv, kdv, 1.0}, c.qd);
  EXPECT_LT(rho_local, 0.4);
  EXPECT_GT(dwellSpectralRadius(linear, kpv, kdv, 1.0, 0.0), 0.95);
  EXPECT_LT(dwellSpectralRadius(linear, kpv, kdv, 1.5, 0.0), 0.3);
  const Scenario s = seedScenario();
  for (const auto& [period, converges] : {std::pair{1.0, false}, std::pair{1.5, true}}) {
    IterativeController controller({kpv, kdv, 1.0}, s.qd);
    SimulationOptions options;
    options.trigger.period = period;
    options.duration = converges ? 12.0 : 60.0;
    EXPECT_EQ(simulate(plant, controller, plant.restingState(s.q0), s.qd, options).converged, converges) << period;
  }
}

}  // namespace
}  // namespace ejtune
