// Long horizons (issue 25): a run that a step or time budget cuts after it met the convergence
// rule on the part it simulated is converged, with the t_c of the run that was not cut.
#include <gtest/gtest.h>

#include <numbers>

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

SimulationResult run(const SimulationOptions& options) {
  const ElasticJointPlant plant(test_arms::seed(), DriveModel::reduced);
  IterativeController controller(kHighGains, kQd);
  return simulate(plant, controller, plant.restingState(kQ0), kQd, options);
}

// The step budget of a 40-s run cuts a 1e8-s one at t ≈ 40 s: t_c ≈ 13.2 s and the band held for
// more than the 6-s window before the cut, so it is converged, with that t_c and the cut said.
// The budget of a 15-s run cuts before t_c + 6 s: not converged (the rule was not met).
TEST(BudgetCut, AfterTheRuleWasMetIsConverged) {
  const SimulationResult truth = run(timer(40.0));
  ASSERT_TRUE(truth.converged);
  SimulationOptions cut = timer(1e8);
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
  SimulationOptions early = timer(1e8);
  early.max_steps = short_truth.steps;
  const SimulationResult e = run(early);
  EXPECT_TRUE(e.budget_cut);
  EXPECT_FALSE(e.converged);
  EXPECT_FALSE(e.convergence_time.has_value());
}

// A time budget is a budget too; an interruption (Ctrl-C) is not: it says nothing about the run.
TEST(BudgetCut, TimeBudgetCountsInterruptionDoesNot) {
  SimulationOptions timed = timer(1e8);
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
