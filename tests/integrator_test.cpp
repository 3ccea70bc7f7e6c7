// The steppers of analysis/integrator.hpp against truths computed without them: the closed-form
// motion of a linear link–spring–rotor pair, the energy of the free undamped iiwa, the order 8 of
// DOP853 by step halving on y' = −y², its stability interval on y' = iωy, and, through the
// simulator, the per-update q, error and t_c of the iiwa against Odeint's RKF78 at 1e-12.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <sys/wait.h>

#include "analysis/dop853_stepper.hpp"
#include "analysis/integrator.hpp"
#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

// Steps with a fixed h (tolerances so loose that every step is accepted) from t = 0 to t_end.
OdeState fixedSteps(AdaptiveStepper& stepper, const OdeSystem& system, OdeState x, double t_end, int steps) {
  double t = 0.0;
  const double h = t_end / steps;
  for (int k = 0; k < steps; ++k) {
    double dt = h;
    EXPECT_TRUE(stepper.tryStep(system, x, t, dt));
  }
  EXPECT_NEAR(t, t_end, 1e-12);
  return x;
}

TEST(Dop853, IsOfOrderEightByStepHalving) {
  // y' = −y², y(0) = 1: y(t) = 1/(1 + t). Halving h divides the global error by 2⁸ = 256.
  const OdeSystem system = [](const OdeState& y, OdeState& dy, double) { dy[0] = -y[0] * y[0]; };
  const double exact = 1.0 / 3.0;
  double previous = NAN;
  for (int steps : {8, 16, 32}) {
    Dop853Stepper stepper(1e10, 1e10);
    const double error = std::abs(fixedSteps(stepper, system, {1.0}, 2.0, steps)[0] - exact);
    if (!std::isnan(previous)) {
      const double order = std::log2(previous / error);
      EXPECT_GT(order, 7.5) << steps << " steps, error " << error;
      EXPECT_LT(order, 9.0) << steps << " steps";
    }
    previous = error;
  }
}

TEST(Dop853, StabilityIntervalOnTheImaginaryAxis) {
  // y' = iy as a rotation of (x0, x1): one step multiplies the radius by |R(ih)|.
  const OdeSystem rotation = [](const OdeState& x, OdeState& dx, double) {
    dx[0] = -x[1];
    dx[1] = x[0];
  };
  auto growth = [&](double h) {
    Dop853Stepper stepper(1e10, 1e10);
    const OdeState x = fixedSteps(stepper, rotation, {1.0, 0.0}, h, 1);
    return std::hypot(x[0], x[1]);
  };
  for (double h : {0.5, 2.0, 4.0, 5.0, 5.9, Dop853Stepper::kImaginaryStabilityBound - 1e-3})
    EXPECT_LE(growth(h), 1.0 + 1e-12) << "h = " << h;
  EXPECT_GT(growth(Dop853Stepper::kImaginaryStabilityBound + 0.02), 1.0);
}

// A one-link planar arm without gravity, link inertia J about its joint, spring K to a rotor B,
// u = 0: J q̈ = −K(q − θ), B θ̈ = K(q − θ). The centre c = (J q + B θ)/(J + B) moves uniformly and
// δ = q − θ oscillates at ω = √(K (1/J + 1/B)); q = c + B/(J + B) δ, θ = c − J/(J + B) δ.
// J = 1e-3, B = 0.5, K = 5000 are the iiwa's wrist joint 7 (ω ≈ 2238 rad/s).
TEST(Integrators, FollowTheClosedFormLinearElasticJoint) {
  const double J = 1e-3, B = 0.5, K = 5000.0;
  const double length = 0.1, mass = 0.3, inertia_com = J - mass * 0.05 * 0.05;
  const Arm arm = makePlanarArm("one-link", {{length, mass, 0.05, 0.0, inertia_com}}, 0.0,
                                Eigen::VectorXd::Constant(1, K), Eigen::VectorXd::Constant(1, B));
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const double q0 = 0.2, theta0 = 0.2 - 1e-3, qdot0 = 0.5, thetadot0 = -0.1;
  const double omega = std::sqrt(K * (1.0 / J + 1.0 / B));
  auto exact = [&](double t) {
    const double c0 = (J * q0 + B * theta0) / (J + B), cdot = (J * qdot0 + B * thetadot0) / (J + B);
    const double d = (q0 - theta0) * std::cos(omega * t) + (qdot0 - thetadot0) / omega * std::sin(omega * t);
    return Eigen::Vector2d(c0 + cdot * t + B / (J + B) * d, c0 + cdot * t - J / (J + B) * d);
  };
  const IterativeGains no_gains{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1), 1.0};
  for (Integrator integrator : {Integrator::rkf78, Integrator::dop853}) {
    SimulationOptions options;
    options.duration = 1.0;
    options.integrator = integrator;
    options.record_series = true;
    PdController controller(no_gains, Eigen::VectorXd::Constant(1, q0));
    const SimulationResult r =
        simulate(plant, controller, Eigen::Vector4d(q0, theta0, qdot0, thetadot0), Eigen::VectorXd::Constant(1, q0), options);
    ASSERT_FALSE(r.diverged) << integratorName(integrator);
    double worst = 0.0;
    for (std::size_t k = 0; k < r.series.time.size(); ++k)
      worst = std::max(worst, (r.series.state[k].head(2) - exact(r.series.time[k])).cwiseAbs().maxCoeff());
    // 2238 rad/s over 1 s is 356 periods of a 1e-3-rad deflection.
    EXPECT_LT(worst, 1e-8) << integratorName(integrator);
    EXPECT_NEAR(r.final_time, 1.0, 1e-12);
  }
}

const Arm& iiwa() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/iiwa7.yaml");
  return arm;
}

TEST(Dop853, ConservesTheEnergyOfTheFreeUndampedIiwa) {
  const ElasticJointPlant plant(iiwa(), DriveModel::reduced);
  OdeState x(28);
  Eigen::Map<Eigen::VectorXd> state(x.data(), 28);
  state = plant.restingState((Eigen::VectorXd(7) << 0.3, 0.8, -0.4, -1.2, 0.5, 0.9, -0.2).finished());
  state.segment(7, 7).array() += 2e-3;                        // wound springs
  state.segment(14, 7) = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);  // moving links
  const std::vector<double> zero_torque(7, 0.0);
  const OdeSystem system = [&](const OdeState& s, OdeState& ds, double) {
    plant.derivatives(s.data(), zero_torque.data(), ds.data());
  };
  const double energy0 = plant.energy(x.data());
  Dop853Stepper stepper(1e-10, 1e-10);
  double t = 0.0, dt = 1e-4;
  stepper.restart(system, x, t);
  // The step limit keeps 0.9·5.96/ρ with ρ the fastest mode (≈ 2300 rad/s here).
  EXPECT_GT(stepper.stableStep(), 0.9 * 5.96 / 2600);
  EXPECT_LT(stepper.stableStep(), 0.9 * 5.96 / 2000);
  long steps = 0;
  while (t < 0.5 - 1e-12) {
    dt = std::min(dt, 0.5 - t);
    if (stepper.tryStep(system, x, t, dt)) ++steps;
  }
  EXPECT_NEAR(plant.energy(x.data()), energy0, 1e-9 * std::abs(energy0) + 1e-9);
  EXPECT_GT(steps, 0);
}

// The benchmark's iiwa run (bench/integrator_bench.cpp), shortened to 5 s: from rest at q = 0 to
// q_d, K_P = K, K_D = 2√(K_P B), β = 0.3, T = 1.5 s, ramp 0.5 s.
SimulationResult iiwaRun(Integrator integrator, double tolerance) {
  const ElasticJointPlant plant(iiwa(), DriveModel::reduced);
  const Eigen::VectorXd K = plant.stiffness(), B = plant.drives().rotor_inertia;
  const Eigen::VectorXd qd = (Eigen::VectorXd(7) << 0.3, 0.8, -0.4, -1.2, 0.5, 0.9, -0.2).finished();
  IterativeController controller(IterativeGains{K, 2.0 * K.cwiseProduct(B).cwiseSqrt(), 0.3}, qd, 0.5);
  SimulationOptions options;
  options.duration = 5.0;
  options.trigger.period = 1.5;
  options.integrator = integrator;
  options.absolute_tolerance = options.relative_tolerance = tolerance;
  return simulate(plant, controller, plant.restingState(Eigen::VectorXd::Zero(7)), qd, options);
}

double worstUpdateDifference(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.updates.size(), b.updates.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.updates.size(), b.updates.size()); ++i) {
    EXPECT_EQ(a.updates[i].time, b.updates[i].time);  // updates are hit exactly
    worst = std::max({worst, (a.updates[i].q - b.updates[i].q).cwiseAbs().maxCoeff(),
                      std::abs(a.updates[i].error - b.updates[i].error)});
  }
  return worst;
}

TEST(Dop853, MatchesTightRkf78AtTheIiwaUpdatesAtLeastAsWellAsRkf78) {
  const SimulationResult reference = iiwaRun(Integrator::rkf78, 1e-12);
  ASSERT_TRUE(reference.converged);
  ASSERT_EQ(reference.updates.size(), 3u);
  // The tuner's stage-2 tolerance: dop853 is at least as close to the reference as rkf78 is.
  const SimulationResult rkf78 = iiwaRun(Integrator::rkf78, 1e-6);
  const SimulationResult dop853 = iiwaRun(Integrator::dop853, 1e-6);
  const double rkf78_difference = worstUpdateDifference(rkf78, reference);
  const double dop853_difference = worstUpdateDifference(dop853, reference);
  EXPECT_LE(dop853_difference, rkf78_difference);
  EXPECT_LT(dop853_difference, 1e-7);
  ASSERT_TRUE(dop853.converged);
  // t_c is the first accepted step inside the band: equal up to about a step (≤ 2.3 ms here).
  EXPECT_NEAR(*dop853.convergence_time, *reference.convergence_time, 5e-3);
  // Fewer steps where the wrist modes bound them (bench/integrator_bench.cpp counts evaluations).
  EXPECT_LT(dop853.steps + dop853.rejected_steps, rkf78.steps + rkf78.rejected_steps);
}

TEST(Dop853, KeepsTheTorqueLimitedSeedRunOfRkf78) {
  // Seed arm, a step reference (no ramp) saturating the motors: the RHS's derivative jumps where
  // the clamp engages, which the error control must resolve (by rejections) as rkf78's does.
  const Arm arm = makePlanarArm("seed", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                         {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                                9.81, Eigen::Vector3d(14210, 29800, 13500), Eigen::Vector3d::Ones());
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  auto run = [&](Integrator integrator, double tolerance) {
    IterativeController controller(IterativeGains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47}, qd);
    SimulationOptions options;
    options.duration = 9.0;
    options.trigger.period = 3.0;
    options.torque_limit = Eigen::Vector3d(400, 300, 150);
    options.integrator = integrator;
    options.absolute_tolerance = options.relative_tolerance = tolerance;
    return simulate(plant, controller, plant.restingState(q0), qd, options);
  };
  const SimulationResult reference = run(Integrator::rkf78, 1e-12);
  ASSERT_TRUE(reference.torque_limited);
  const SimulationResult rkf78 = run(Integrator::rkf78, 1e-9), dop853 = run(Integrator::dop853, 1e-9);
  EXPECT_TRUE(dop853.torque_limited);
  EXPECT_LT(worstUpdateDifference(dop853, reference), 1e-7);
  EXPECT_LT(worstUpdateDifference(rkf78, reference), 1e-7);
}

// The run's bookkeeping is the simulator's, whatever the stepper: early ends keep t_c, the step
// budget and divergence are results (as tests/simulator_updates_test.cpp checks for rkf78).
TEST(Dop853, KeepsTheSimulatorsEarlyEndsBudgetAndDivergence) {
  const Arm arm = makePlanarArm("seed", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                         {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                                9.81, Eigen::Vector3d(14210, 29800, 13500), Eigen::Vector3d::Ones());
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  auto run = [&](SimulationOptions options, const IterativeGains& gains) {
    IterativeController controller(gains, qd);
    options.trigger.period = 3.0;
    options.integrator = Integrator::dop853;
    return simulate(plant, controller, plant.restingState(q0), qd, options);
  };
  const IterativeGains high{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47};
  SimulationOptions options;
  options.duration = 40.0;
  const SimulationResult full = run(options, high);
  ASSERT_TRUE(full.converged);
  options.stop_when_converged = true;
  const SimulationResult stopped = run(options, high);
  ASSERT_TRUE(stopped.converged);
  EXPECT_DOUBLE_EQ(*stopped.convergence_time, *full.convergence_time);
  EXPECT_GE(stopped.final_time, *full.convergence_time + 6.0 - 1e-9);
  EXPECT_LE(stopped.final_time, *full.convergence_time + 6.0 + options.max_step);

  SimulationOptions budget;
  budget.max_steps = 100;
  const SimulationResult short_of_steps = run(budget, high);
  EXPECT_EQ(short_of_steps.steps, 100);
  EXPECT_FALSE(short_of_steps.stop_reason.empty());
  EXPECT_FALSE(short_of_steps.diverged);

  SimulationOptions five_seconds;
  five_seconds.duration = 5.0;
  const SimulationResult absurd = run(five_seconds, {Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Zero(), 1e-6});
  EXPECT_TRUE(absurd.diverged);
  ASSERT_TRUE(absurd.divergence_time.has_value());
  EXPECT_LT(*absurd.divergence_time, 5.0);
}

TEST(Integrators, AreSelectedOnTheCommandLine) {
  const std::string base = std::string(EJTUNE_BINARY) + " simulate " EJTUNE_SOURCE_DIR
                           "/arms/seed-3r.yaml --kp 600,500,400 --kd 200 --beta 0.47 --q0=-pi/2,0,0"
                           " --qd=pi/4,0,pi/2 --duration 1 --json > /dev/null 2>&1";
  EXPECT_EQ(std::system((base + " --integrator dop853").c_str()), 0);
  const int bad = std::system((base + " --integrator rk4").c_str());
  ASSERT_TRUE(WIFEXITED(bad));
  EXPECT_EQ(WEXITSTATUS(bad), 2);
}

TEST(Integrators, AreNamed) {
  EXPECT_EQ(parseIntegrator("dop853"), Integrator::dop853);
  EXPECT_EQ(parseIntegrator("rkf78"), Integrator::rkf78);
  EXPECT_FALSE(parseIntegrator("rk4").has_value());
}

}  // namespace
}  // namespace ejtune
