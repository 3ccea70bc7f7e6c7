// Long horizons (issue 25). A run that sits at its fixed point is fast-forwarded to the end of its
// horizon (analysis/fixed_point.hpp): checked against the same run integrated to the end, the
// truth, on what the result reports (t_c, the updates, the final state, the peaks), and for a
// 1e8-s horizon at the cost of the simulated part. A run that a step or time budget cuts after it
// met the convergence rule on the part it simulated is converged, with the t_c of the run that
// was not cut.
#include <gtest/gtest.h>

#include <numbers>

#include "analysis/fixed_point.hpp"
#include "analysis/simulator.hpp"
#include "controller/iterative_controller.hpp"
#include "test_arms.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kQ0(-kPi / 2, 0, 0), kQd(kPi / 4, 0, kPi / 2);
const IterativeGains kHighGains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d(200, 200, 200), 0.47};

SimulationOptions timer(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.trigger.kind = UpdateTrigger::Kind::timer;
  o.trigger.period = 3.0;
  return o;
}

SimulationOptions integrated(SimulationOptions o) {
  o.fast_forward = false;
  return o;
}

SimulationResult run(const SimulationOptions& options, double ramp = 0.0) {
  const ElasticJointPlant plant(test_arms::seed(), DriveModel::reduced);
  IterativeController controller(kHighGains, kQd, ramp);
  return simulate(plant, controller, plant.restingState(kQ0), kQd, options);
}

// The torque a position resolution r makes through the stiffest spring and law on the seed arm.
double torqueOf(double r) { return (29800.0 + 600.0 / 0.47) * r; }

// What a fast-forwarded run reports is what the integrated one does, to the fast-forward's
// resolution: the same simulated part, the same t_c, peaks, update count and times, and every
// update and the final state of the rest within the resolution of the state it was found in.
void expectSameRun(const SimulationResult& fast, const SimulationResult& truth) {
  ASSERT_TRUE(fast.fast_forward.has_value());
  ASSERT_FALSE(truth.fast_forward.has_value());
  const FastForward& f = *fast.fast_forward;
  const double r = f.resolution;
  EXPECT_GT(r, 0.0);
  EXPECT_LE(f.deviation, r);
  EXPECT_EQ(fast.converged, truth.converged);
  ASSERT_TRUE(fast.convergence_time && truth.convergence_time);
  EXPECT_DOUBLE_EQ(*fast.convergence_time, *truth.convergence_time);
  EXPECT_DOUBLE_EQ(fast.final_time, truth.final_time);
  EXPECT_NEAR(fast.final_error, truth.final_error, r);
  EXPECT_LE((fast.final_q - truth.final_q).cwiseAbs().maxCoeff(), 2 * r);
  EXPECT_LE((fast.final_theta - truth.final_theta).cwiseAbs().maxCoeff(), 2 * r);
  for (int j = 0; j < fast.peak_torque.size(); ++j) {
    EXPECT_DOUBLE_EQ(fast.peak_torque[j], truth.peak_torque[j]);
    EXPECT_DOUBLE_EQ(fast.peak_speed[j], truth.peak_speed[j]);
    EXPECT_DOUBLE_EQ(fast.peak_spring_torque[j], truth.peak_spring_torque[j]);
  }
  ASSERT_EQ(fast.updateCount(), static_cast<long>(truth.updates.size()));
  EXPECT_NEAR(f.last_update, truth.updates.back().time, 1e-9);
  const UpdateRecord& last = fast.updates.back();
  EXPECT_DOUBLE_EQ(last.time, f.from);
  for (size_t i = 0; i < truth.updates.size(); ++i) {
    const UpdateRecord& u = truth.updates[i];
    if (i < fast.updates.size()) {  // the simulated part is the same simulation
      EXPECT_EQ(u.time, fast.updates[i].time);
      EXPECT_EQ((u.q - fast.updates[i].q).cwiseAbs().maxCoeff(), 0.0) << "update " << i + 1;
      continue;
    }
    EXPECT_NEAR(u.time, f.from + static_cast<double>(i + 1 - fast.updates.size()) * f.period, 1e-9);
    EXPECT_LE((u.q - last.q).cwiseAbs().maxCoeff(), 2 * r) << "update " << i + 1;
    EXPECT_LE((u.theta - last.theta).cwiseAbs().maxCoeff(), 2 * r) << "update " << i + 1;
    EXPECT_LE((u.theta_d - last.theta_d).cwiseAbs().maxCoeff(), 4 * r) << "update " << i + 1;
    EXPECT_LE((u.u - last.u).cwiseAbs().maxCoeff(), torqueOf(2 * r)) << "update " << i + 1;
    EXPECT_NEAR(u.error, last.error, 2 * r) << "update " << i + 1;
  }
}

// The test of analysis/fixed_point.hpp on states made to sit at the seed arm's fixed point (q_d,
// θ* = q_d + K⁻¹g(q_d), u* = K(θ* − q_d), at rest), with atol = rtol = 1e-9: the resolution of
// q_d,1 = π/4 is 1.8e-9 rad, of a speed 1e-9 rad/s. Updates at 3, 6, 9 s: the first learns (from
// u_0 = 0), the next two sit at the fixed point, and the third returns the rest of 100 s.
TEST(FixedPointWatch, IsTheDocumentedTest) {
  const ElasticJointPlant plant(test_arms::seed(), DriveModel::reduced);
  const SimulationOptions options = timer(100.0);
  const Eigen::VectorXd theta_star = plant.restingMotorPosition(kQd);
  const Eigen::VectorXd u_star = plant.stiffness().cwiseProduct(theta_star - kQd);
  auto state = [&](double dq, double speed) {
    Eigen::VectorXd x(12);
    x << kQd.array() + dq, theta_star, Eigen::VectorXd::Constant(6, speed);
    return x;
  };
  const Eigen::VectorXd rest = state(0.0, 0.0);
  auto third = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u, double t = 9.0, bool ready = true) {
    FixedPointWatch watch(plant, kHighGains, kQd, options);
    EXPECT_FALSE(watch.update(3.0, rest.data(), u_star, theta_star, true));  // u_0 = 0 → u*: it learned
    EXPECT_FALSE(watch.update(6.0, x.data(), u, theta_star, ready));         // once at the point: not yet
    return watch.update(t, x.data(), u, theta_star, ready);
  };
  const auto f = third(rest, u_star);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->from, 9.0);
  EXPECT_EQ(f->period, 3.0);
  EXPECT_EQ(f->updates, 30);  // 12, 15, .., 99 s
  EXPECT_EQ(f->last_update, 99.0);
  EXPECT_EQ(f->deviation, 0.0);
  EXPECT_DOUBLE_EQ(f->resolution, 1e-9 * (1.0 + std::max(kQd.maxCoeff(), theta_star.maxCoeff())));
  EXPECT_TRUE(third(state(0.5e-9, 0.0), u_star).has_value());   // within the resolution
  EXPECT_FALSE(third(state(5e-9, 0.0), u_star).has_value());    // beyond it
  EXPECT_TRUE(third(state(0.0, 0.5e-9), u_star).has_value());   // at rest
  EXPECT_FALSE(third(state(0.0, 5e-9), u_star).has_value());    // moving
  EXPECT_FALSE(third(rest, u_star.array() + 1e-3).has_value()); // not the fixed point's torque
  EXPECT_FALSE(third(rest, u_star, 9.5).has_value());           // iterations of 3 and 3.5 s
  EXPECT_FALSE(third(rest, u_star, 9.0, false).has_value());    // ended off the clock
}

// The seed's "high" run reaches its fixed point at t ≈ 51 s (the update changes θ_d by ~1e-11
// rad, the integrator's noise at 1e-9): over 60 and 120 s, with a step and with a ramp, the
// fast-forward reports what integrating the rest does.
TEST(FastForward, ContinuousLoopMatchesTheIntegratedRun) {
  for (double ramp : {0.0, 1.0})
    for (double duration : {60.0, 120.0}) {
      SCOPED_TRACE(testing::Message() << "ramp " << ramp << ", " << duration << " s");
      const SimulationResult fast = run(timer(duration), ramp);
      expectSameRun(fast, run(integrated(timer(duration)), ramp));
      EXPECT_LT(fast.fast_forward->from, 55.0);
    }
}

// A horizon of 1e8 s costs what its simulated part does, and says the same: converged with the
// t_c of the 60-s run, 33 333 333 updates (every 3 s before the end), a series of the simulated
// part and one sample at the end. Its simulated part is the 60-s run's, step for step (times are
// compared to 1e-12 of themselves, not of the horizon: 1e-4 s here would snap steps).
TEST(FastForward, EndlessHorizonCostsItsSimulatedPart) {
  SimulationOptions endless = timer(1e8);
  endless.record_series = true;
  const SimulationResult r = run(endless);
  SimulationOptions minute = timer(60.0);
  minute.record_series = true;
  const SimulationResult truth = run(integrated(minute));
  ASSERT_TRUE(r.fast_forward.has_value());
  EXPECT_TRUE(r.converged);
  EXPECT_DOUBLE_EQ(*r.convergence_time, *truth.convergence_time);
  EXPECT_EQ(r.final_time, 1e8);
  EXPECT_EQ(r.updateCount(), 33'333'333);
  EXPECT_NEAR(r.fast_forward->last_update, 99'999'999.0, 1e-6);
  EXPECT_LE(r.steps, truth.steps);
  EXPECT_LE(r.series.time.size(), truth.series.time.size() + 1);
  EXPECT_EQ(r.series.time.back(), 1e8);
  EXPECT_EQ(r.series.state.back(), r.series.state[r.series.time.size() - 2]);  // the rest is the state it was found in
  EXPECT_LE(r.final_error, r.fast_forward->resolution);
  const SimulationResult minute_fast = run(timer(60.0));
  ASSERT_TRUE(minute_fast.fast_forward.has_value());
  EXPECT_EQ(r.steps, minute_fast.steps);
  EXPECT_EQ(r.fast_forward->from, minute_fast.fast_forward->from);
  EXPECT_EQ(r.final_error, minute_fast.final_error);
}

SimulationOptions sampled(double duration, UpdateTrigger::Kind kind = UpdateTrigger::Kind::timer) {
  SimulationOptions o = timer(duration);
  o.trigger.kind = kind;
  o.sampling.rate = 1000.0;  // a 1-kHz controller, one sample of delay
  o.sampling.delay = 1;
  return o;
}

// The sampled loop: its updates come on the sample grid, with the timer (from t = 48 s) and with
// the velocity trigger (every 0.5 s once at rest: the dwell on the grid), and the fast-forward
// reports what integrating the rest, sample by sample, does.
TEST(FastForward, SampledLoopMatchesTheIntegratedRun) {
  using Kind = UpdateTrigger::Kind;
  for (const auto& [kind, duration] : {std::pair{Kind::timer, 60.0}, {Kind::velocity, 90.0}}) {
    SCOPED_TRACE(testing::Message() << "trigger " << toString(kind) << ", " << duration << " s");
    const SimulationResult fast = run(sampled(duration, kind));
    expectSameRun(fast, run(integrated(sampled(duration, kind))));
    EXPECT_LT(fast.steps, duration * 1000.0);
  }
}

// Position noise: every sample reads a new draw, no update repeats the last, and nothing is
// fast-forwarded; a budget that cuts such a run after the band held for a settle window still
// leaves it converged, with the t_c of the run that was not cut.
TEST(FastForward, NotWithPositionNoiseWhereTheBudgetRuleStillHolds) {
  SimulationOptions noisy = sampled(30.0);
  noisy.sampling.position_noise = 1e-7;
  const SimulationResult truth = run(noisy);
  ASSERT_TRUE(truth.converged);
  EXPECT_FALSE(truth.fast_forward.has_value());
  SimulationOptions endless = noisy;
  endless.duration = 1e8;
  endless.max_steps = truth.steps;
  const SimulationResult cut = run(endless);
  EXPECT_FALSE(cut.fast_forward.has_value());
  EXPECT_TRUE(cut.budget_cut);
  EXPECT_NEAR(cut.final_time, 30.0, 0.01);
  EXPECT_TRUE(cut.converged);
  ASSERT_TRUE(cut.convergence_time.has_value());
  EXPECT_DOUBLE_EQ(*cut.convergence_time, *truth.convergence_time);
}

// Where the rest is not known, nothing is fast-forwarded: a velocity trigger ends each iteration at
// an integrator step, which error control places anew each time (the seed's iterations differ by
// up to 9 ms at rest); and a run that is not at its fixed point (the seed's "low-kd200" scenario,
// which oscillates).
TEST(FastForward, NotWhereTheRestIsUnknown) {
  SimulationOptions velocity = timer(150.0);
  velocity.trigger.kind = UpdateTrigger::Kind::velocity;
  const SimulationResult v = run(velocity);
  EXPECT_TRUE(v.converged);
  EXPECT_FALSE(v.fast_forward.has_value());

  Arm low_arm = test_arms::seed();  // the seed's "low" scenario: K = (1500, 1000, 500), K_D = 200
  low_arm.drives.stiffness = Eigen::Vector3d(1500, 1000, 500);
  rebuildPlanarModel(low_arm);
  const ElasticJointPlant plant(low_arm, DriveModel::reduced);
  IterativeController low({Eigen::Vector3d(7.5, 5, 0.75), Eigen::Vector3d(200, 200, 200), 1.0 / 400}, kQd);
  SimulationOptions every_2s = timer(120.0);
  every_2s.trigger.period = 2.0;
  const SimulationResult l = simulate(plant, low, plant.restingState(kQ0), kQd, every_2s);
  EXPECT_FALSE(l.converged);
  EXPECT_FALSE(l.fast_forward.has_value());
  EXPECT_EQ(l.final_time, 120.0);
}

// The step budget of a 40-s run cuts a 1e8-s one at t ≈ 40 s: t_c ≈ 13.2 s and the band held for
// more than the 6-s window before the cut, so it is converged, with that t_c and the cut said.
// The budget of a 15-s run cuts before t_c + 6 s: not converged (the rule was not met).
TEST(BudgetCut, AfterTheRuleWasMetIsConverged) {
  const SimulationResult truth = run(timer(40.0));
  ASSERT_TRUE(truth.converged);
  SimulationOptions cut = integrated(timer(1e8));
  cut.max_steps = truth.steps;
  const SimulationResult r = run(cut);
  EXPECT_TRUE(r.budget_cut);
  EXPECT_NE(r.stop_reason.find("step budget reached at t = "), std::string::npos) << r.stop_reason;
  EXPECT_NEAR(r.final_time, 40.0, 0.1);
  EXPECT_TRUE(r.converged);
  ASSERT_TRUE(r.convergence_time.has_value());
  EXPECT_DOUBLE_EQ(*r.convergence_time, *truth.convergence_time);
  EXPECT_NE(r.briefReport().find("where the run was cut: step budget"), std::string::npos) << r.briefReport();

  const SimulationResult short_truth = run(timer(15.0));
  SimulationOptions early = integrated(timer(1e8));
  early.max_steps = short_truth.steps;
  const SimulationResult e = run(early);
  EXPECT_TRUE(e.budget_cut);
  EXPECT_FALSE(e.converged);
  EXPECT_FALSE(e.convergence_time.has_value());
}

// A time budget is a budget too; an interruption (Ctrl-C) is not: it says nothing about the run.
TEST(BudgetCut, TimeBudgetCountsInterruptionDoesNot) {
  SimulationOptions timed = integrated(timer(1e8));
  timed.max_seconds = 0.2;
  const SimulationResult r = run(timed);
  ASSERT_TRUE(r.budget_cut) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("time budget"), std::string::npos);
  EXPECT_EQ(r.converged, r.final_time > 13.3 + 6.0) << r.final_time;

  std::atomic<bool> cancel{true};
  SimulationOptions interrupted = timer(40.0);
  interrupted.cancel = &cancel;
  const SimulationResult i = run(interrupted);
  EXPECT_EQ(i.stop_reason, "interrupted");
  EXPECT_FALSE(i.budget_cut);
  EXPECT_FALSE(i.converged);
}

}  // namespace
}  // namespace ejtune
