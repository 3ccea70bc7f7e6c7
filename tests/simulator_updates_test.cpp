// The simulator's bookkeeping (SPEC §2, §8), each property checked against its definition:
// the update law on the recorded states, when the triggers fire, the convergence time as
// defined, torque continuity with a ramp and the closed-form jump of a step, the torque limit,
// the baselines' equilibria (a Newton solve here), and divergence as a result.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "controller/iterative_controller.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/pd_gravity_controller.hpp"
#include "analysis/pid_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;

Arm seedArm(const Eigen::Vector3d& stiffness = {14210, 29800, 13500}) {
  return makePlanarArm("seed", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                       9.81, stiffness, Eigen::Vector3d::Ones());
}

const Eigen::Vector3d kQ0(-kPi / 2, 0, 0), kQd(kPi / 4, 0, kPi / 2);
const IterativeGains kHighGains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d(200, 200, 200), 0.47};

SimulationOptions timerOptions(double duration, double period = 3.0) {
  SimulationOptions o;
  o.duration = duration;
  o.trigger.kind = UpdateTrigger::Kind::timer;
  o.trigger.period = period;
  return o;
}

SimulationResult runIterative(const Arm& arm, const IterativeGains& gains, const SimulationOptions& options,
                              double ramp = 0.0, DriveModel model = DriveModel::reduced) {
  const ElasticJointPlant plant(arm, model);
  IterativeController controller(gains, kQd, ramp);
  return simulate(plant, controller, plant.restingState(kQ0), kQd, options);
}

double motorSpeed(const Eigen::VectorXd& x) { return x.tail(3).norm(); }

// u_i = u_{i−1} + (K_P/β)(θ_{d,i−1} − θ_i), θ_{d,i} = θ_i + (q_d − q_i), u_0 = 0, θ_{d,0} = q_d,
// error = ‖q_d − q_i‖₂ — on the states the records hold.
TEST(SimulatorUpdates, RecordsFollowTheUpdateLaw) {
  const SimulationResult r = runIterative(seedArm(), kHighGains, timerOptions(12.0));
  ASSERT_EQ(r.updates.size(), 3u);  // at 3, 6, 9 s: none at the horizon's end
  const Eigen::VectorXd kp = kHighGains.kp / kHighGains.beta;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(3), theta_d = kQd;
  for (size_t i = 0; i < r.updates.size(); ++i) {
    const UpdateRecord& rec = r.updates[i];
    EXPECT_NEAR(rec.time, 3.0 * (i + 1), 1e-12);
    u += kp.cwiseProduct(theta_d - rec.theta);
    theta_d = rec.theta + (kQd - rec.q);
    EXPECT_LE((rec.u - u).cwiseAbs().maxCoeff(), 1e-9 * (1 + u.norm())) << "update " << i + 1;
    EXPECT_LE((rec.theta_d - theta_d).cwiseAbs().maxCoeff(), 1e-12) << "update " << i + 1;
    EXPECT_NEAR(rec.error, (kQd - rec.q).norm(), 1e-14);
  }
  EXPECT_NEAR(r.final_time, 12.0, 1e-12);
  EXPECT_NEAR(r.final_error, (kQd - r.final_q).norm(), 1e-14);
}

// t_c: from then on every sample has ‖q − q_d‖∞ ≤ tol, the sample before does not; and the run
// counts as converged only with max(2T, 2 s) of horizon after t_c.
TEST(SimulatorUpdates, ConvergenceTimeIsAsDefined) {
  for (double duration : {30.0, 18.0}) {
    SimulationOptions options = timerOptions(duration);
    options.record_series = true;
    const SimulationResult r = runIterative(seedArm(), kHighGains, options);
    const auto& ts = r.series;
    ASSERT_FALSE(ts.time.empty());
    std::optional<double> settled;
    for (size_t k = 0; k < ts.time.size(); ++k) {
      const double err = (ts.state[k].head(3) - kQd).cwiseAbs().maxCoeff();
      if (err > options.tolerance) settled.reset();
      else if (!settled) settled = ts.time[k];
    }
    ASSERT_TRUE(settled.has_value());
    const bool long_enough = duration - *settled >= std::max(2.0 * 3.0, 2.0);
    EXPECT_EQ(r.converged, long_enough) << "duration " << duration << ", settled at " << *settled;
    if (long_enough) {
      EXPECT_DOUBLE_EQ(*r.convergence_time, *settled);
    } else {
      EXPECT_FALSE(r.convergence_time.has_value());
    }
  }
}

// The early ends a search uses keep the definition: stop_when_converged ends the run one settle
// window (max(2T, 2 s)) after t_c with the same t_c; converge_by past t_c changes nothing, and
// before t_c cuts the run while it is still outside the band.
TEST(SimulatorUpdates, EarlyEndsKeepTheConvergenceTime) {
  const SimulationResult full = runIterative(seedArm(), kHighGains, timerOptions(40.0));
  ASSERT_TRUE(full.converged);
  const double t_c = *full.convergence_time, window = 6.0;

  SimulationOptions stop = timerOptions(40.0);
  stop.stop_when_converged = true;
  const SimulationResult stopped = runIterative(seedArm(), kHighGains, stop);
  ASSERT_TRUE(stopped.converged);
  EXPECT_DOUBLE_EQ(*stopped.convergence_time, t_c);
  EXPECT_GE(stopped.final_time, t_c + window - 1e-9);
  EXPECT_LE(stopped.final_time, t_c + window + stop.max_step);

  SimulationOptions late = timerOptions(40.0);
  late.converge_by = t_c + 0.5;
  const SimulationResult after = runIterative(seedArm(), kHighGains, late);
  EXPECT_TRUE(after.converged);
  EXPECT_FALSE(after.cut_off);
  EXPECT_DOUBLE_EQ(*after.convergence_time, t_c);
  EXPECT_EQ(after.updates.size(), full.updates.size());
  EXPECT_DOUBLE_EQ(after.final_time, full.final_time);

  SimulationOptions early = timerOptions(40.0);
  early.converge_by = t_c - 0.5;
  const SimulationResult cut = runIterative(seedArm(), kHighGains, early);
  EXPECT_TRUE(cut.cut_off);
  EXPECT_FALSE(cut.converged);
  EXPECT_FALSE(cut.diverged);
  EXPECT_GT(cut.final_time, t_c - 0.5);
  EXPECT_LT(cut.final_time, t_c);
  EXPECT_GT((cut.final_q - kQd).cwiseAbs().maxCoeff(), stop.tolerance);
}

// velocity: an iteration ends at the first step end with ‖θ̇‖ < thr once it has lasted min_dwell.
// either: the same, or at T, whichever comes first.
TEST(SimulatorUpdates, VelocityAndEitherTriggersFireAsDefined) {
  for (UpdateTrigger::Kind kind : {UpdateTrigger::Kind::velocity, UpdateTrigger::Kind::either}) {
    SimulationOptions options = timerOptions(16.0, 2.0);
    options.trigger.kind = kind;
    options.trigger.threshold = 1e-3;
    options.trigger.min_dwell = 0.5;
    options.record_series = true;
    const SimulationResult r = runIterative(seedArm(), kHighGains, options);
    ASSERT_FALSE(r.diverged);
    ASSERT_GE(r.updates.size(), 3u);
    const auto& ts = r.series;
    double start = 0.0;
    size_t k = 0;
    for (const UpdateRecord& rec : r.updates) {
      const double dwell = rec.time - start;
      EXPECT_GE(dwell, options.trigger.min_dwell - 1e-12);
      // Samples of this iteration before its end: the trigger must not have been due yet.
      for (; k < ts.time.size() && ts.time[k] < rec.time; ++k) {
        if (ts.time[k] > start && ts.time[k] - start >= options.trigger.min_dwell) {
          EXPECT_GE(motorSpeed(ts.state[k]), options.trigger.threshold) << "missed a firing at t = " << ts.time[k];
        }
      }
      ASSERT_LT(k, ts.time.size());
      const bool by_timer = kind == UpdateTrigger::Kind::either && std::abs(dwell - options.trigger.period) < 1e-9;
      if (!by_timer) {
        EXPECT_LT(motorSpeed(ts.state[k]), options.trigger.threshold) << "update at " << rec.time;
      }
      if (kind == UpdateTrigger::Kind::either) {
        EXPECT_LE(dwell, options.trigger.period + 1e-9);
      }
      start = rec.time;
    }
  }
}

// SPEC §2's numbers for "medium" with K_P = 400, K_D = 400, β = 0.25, T = 2.5 s: a step needs
// K_P/β · (q_d,1 − q_0,1) = 1600 · 3π/4 = 3770 Nm on joint 1 (at t = 0, θ_0 = q_0 since g(q_0) = 0),
// a 1.2 s ramp 413 Nm. With the ramp u is continuous across updates; with a step it jumps by
// exactly (K_P/β)(θ_{d,i} − θ_i) = (K_P/β)(q_d − q_i).
TEST(SimulatorUpdates, RampKeepsTheTorqueContinuousAndSmall) {
  const Arm arm = seedArm({2100, 4500, 1500});
  const IterativeGains gains{Eigen::Vector3d::Constant(400), Eigen::Vector3d::Constant(400), 0.25};
  const Eigen::VectorXd kp = gains.kp / gains.beta;
  SimulationOptions options = timerOptions(12.0, 2.5);
  options.record_series = true;
  for (double ramp : {0.0, 1.2}) {
    const SimulationResult r = runIterative(arm, gains, options, ramp);
    ASSERT_FALSE(r.diverged);
    const auto& ts = r.series;
    if (ramp == 0.0) {
      EXPECT_NEAR(r.peak_torque[0], 1600 * 3 * kPi / 4, 1e-6);
      EXPECT_NEAR(ts.torque.front()[0], 1600 * 3 * kPi / 4, 1e-6);
    } else {
      EXPECT_NEAR(r.peak_torque[0], 413, 0.01 * 413);
      EXPECT_LE(ts.torque.front().cwiseAbs().maxCoeff(), 1e-12);  // u(0) = 0: starts from rest
    }
    // At each update the series holds the state twice: before and after.
    size_t seen = 0;
    for (size_t k = 0; k + 1 < ts.time.size(); ++k) {
      if (ts.time[k + 1] != ts.time[k] || seen >= r.updates.size()) continue;
      const UpdateRecord& rec = r.updates[seen++];
      ASSERT_DOUBLE_EQ(ts.time[k], rec.time);
      const Eigen::VectorXd jump = ts.torque[k + 1] - ts.torque[k];
      const Eigen::VectorXd expected =
          ramp == 0.0 ? Eigen::VectorXd(kp.cwiseProduct(kQd - rec.q)) : Eigen::VectorXd::Zero(3);
      EXPECT_LE((jump - expected).cwiseAbs().maxCoeff(), 1e-8 * (1 + kp.maxCoeff())) << "ramp " << ramp << " at " << rec.time;
    }
    EXPECT_EQ(seen, r.updates.size());
  }
}

TEST(SimulatorUpdates, TorqueLimitClipsTheAppliedTorque) {
  SimulationOptions options = timerOptions(6.0);
  options.torque_limit = Eigen::Vector3d(800, 800, 800);
  const SimulationResult r = runIterative(seedArm(), kHighGains, options);
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.torque_limited);
  EXPECT_LE(r.peak_torque.maxCoeff(), 800 + 1e-9);
  // The step at t = 0 alone demands (K_P/β)(q_d − q_0) on joint 1 (later demands may be larger:
  // the clipped motor lags and overshoots).
  EXPECT_GE(r.peak_demanded_torque[0], 600 / 0.47 * 3 * kPi / 4 - 1e-6);
  const SimulationResult free = runIterative(seedArm(), kHighGains, timerOptions(6.0));
  EXPECT_FALSE(free.torque_limited);
  EXPECT_NEAR(free.peak_torque[0], 600 / 0.47 * 3 * kPi / 4, 1e-6);
}

// Plain PD on the motor, u = K_P'(q_d − θ) − K_D θ̇: it rests where
// g(q) + K_P'(q + K⁻¹g(q) − q_d) = 0 (Newton here), short of q_d.
TEST(SimulatorUpdates, PdBaselineRestsAtItsStaticEquilibrium) {
  const Arm arm = seedArm();
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  PdController pd(kHighGains, kQd);
  const SimulationResult r = simulate(plant, pd, plant.restingState(kQ0), kQd, timerOptions(40.0));
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.updates.empty());
  EXPECT_FALSE(r.converged);
  const Eigen::VectorXd kp = kHighGains.kp / kHighGains.beta, K = arm.drives.stiffness;
  Eigen::VectorXd q = kQd, g(3);
  Eigen::MatrixXd G(3, 3);
  for (int it = 0; it < 50; ++it) {
    arm.rigid->gravity(q, g);
    arm.rigid->gravityJacobian(q, G);
    const Eigen::VectorXd F = g + kp.cwiseProduct(q + g.cwiseQuotient(K) - kQd);
    Eigen::MatrixXd J = G;
    for (int i = 0; i < 3; ++i) J.row(i) += kp[i] * (Eigen::RowVector3d::Unit(i) + G.row(i) / K[i]);
    q -= J.lu().solve(F);
  }
  EXPECT_LE((r.final_q - q).cwiseAbs().maxCoeff(), 1e-6) << r.final_q.transpose() << " vs " << q.transpose();
  EXPECT_GT((kQd - q).norm(), 0.1);  // the steady-state error the learning removes
}

// Exact gravity compensation and PID both reach q_d itself.
TEST(SimulatorUpdates, GravityCompensatedAndPidBaselinesReachTheTarget) {
  const Arm arm = seedArm();
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  PdGravityController pdg(kHighGains, kQd, plant);
  PidController pid(kHighGains, 0.5 * kHighGains.kp / kHighGains.beta, kQd);
  for (Controller* c : {static_cast<Controller*>(&pdg), static_cast<Controller*>(&pid)}) {
    const SimulationResult r = simulate(plant, *c, plant.restingState(kQ0), kQd, timerOptions(30.0));
    ASSERT_FALSE(r.diverged) << c->name();
    EXPECT_TRUE(r.converged) << c->name();
    EXPECT_LT(r.final_error, 1e-6) << c->name();
  }
}

// The complete model with n = 100 differs from the reduced one by the rotor coupling B/n = 1 %.
TEST(SimulatorUpdates, CompleteModelIsCloseToTheReducedOneForLargeReductions) {
  const SimulationResult reduced = runIterative(seedArm(), kHighGains, timerOptions(12.0));
  const SimulationResult complete = runIterative(seedArm(), kHighGains, timerOptions(12.0), 0.0, DriveModel::complete);
  ASSERT_EQ(reduced.updates.size(), complete.updates.size());
  for (size_t i = 0; i < reduced.updates.size(); ++i)
    EXPECT_NEAR(complete.updates[i].error, reduced.updates[i].error, 0.01 * reduced.updates[i].error);
}

// A run that blows up is a result: diverged, with its time, never an exception. Two kinds:
// absurd gains (K_P/β = 1e15) and a learning map that grows (soft joints holding the arm up,
// where ∂g/∂q is negative and larger than K).
TEST(SimulatorUpdates, DivergenceIsAResult) {
  {
    const IterativeGains absurd{Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Zero(), 1e-6};
    SimulationResult r;
    ASSERT_NO_THROW(r = runIterative(seedArm(), absurd, timerOptions(5.0)));
    EXPECT_TRUE(r.diverged);
    EXPECT_FALSE(r.converged);
    ASSERT_TRUE(r.divergence_time.has_value());
    EXPECT_LT(*r.divergence_time, 5.0);
  }
  {
    const Arm soft = seedArm({50, 50, 50});
    const ElasticJointPlant plant(soft, DriveModel::reduced);
    const Eigen::Vector3d up(kPi / 2, 0, 0);
    IterativeController controller({Eigen::Vector3d::Constant(2000), Eigen::Vector3d::Constant(10), 0.01}, up);
    SimulationResult r;
    ASSERT_NO_THROW(r = simulate(plant, controller, plant.restingState(kQ0), up, timerOptions(30.0)));
    EXPECT_TRUE(r.diverged);
    ASSERT_TRUE(r.divergence_time.has_value());
    EXPECT_LT(*r.divergence_time, 30.0);
    EXPECT_FALSE(r.divergence_reason.empty());
    // Before it ran away, the learning made the error grow from update to update.
    ASSERT_GE(r.updates.size(), 3u);
    EXPECT_GT(r.updates[2].error, r.updates[0].error);
  }
}

}  // namespace
}  // namespace ejtune
