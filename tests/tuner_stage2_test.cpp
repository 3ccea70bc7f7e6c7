// Stage 2's scoring of candidates, against one plain simulate per scenario: the early end of a
// decided run keeps t_c, the scan's cut-off keeps the candidates that beat it, and a run the CPU
// deadline did not start leaves its candidate incomplete (never scored from missing data).
#include <gtest/gtest.h>

#include <limits>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "tuner/stage2_nlopt.hpp"

namespace ejtune {
namespace {

struct Seed {
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  ElasticJointPlant plant{arm, DriveModel::reduced};
  Candidate high = [] {  // the seed report's "high" gains as a stage-2 candidate (K_P' = K_P/β)
    Candidate c;
    c.kp_over_beta = Eigen::Vector3d(600, 500, 400) / 0.47;
    c.kd = Eigen::Vector3d::Constant(200);
    c.trigger.period = 3.0;
    return c;
  }();
  std::vector<Scenario> scenarios{seedScenario(), {Eigen::Vector3d(0.3, -0.5, 0.2), Eigen::Vector3d(-0.4, 0.6, 1.0), "b"}};
};

// t_c of one scenario from a plain simulate over `horizon` (no early end).
double plainConvergenceTime(const Seed& s, const Scenario& scenario, double horizon, double tolerance) {
  IterativeController controller({s.high.kp_over_beta, s.high.kd, 1.0}, scenario.qd, s.high.ramp);
  SimulationOptions options;
  options.trigger = s.high.trigger;
  options.duration = horizon;
  options.tolerance = tolerance;
  const SimulationResult r = simulate(s.plant, controller, s.plant.restingState(scenario.q0), scenario.qd, options);
  EXPECT_TRUE(r.converged);
  return r.convergence_time.value_or(std::numeric_limits<double>::infinity());
}

TEST(Stage2Score, EarlyEndsKeepTheWorstConvergenceTime) {
  const Seed s;
  ThreadPool pool(2);
  RunSettings run;
  run.stop_when_converged = true;
  const double horizon = 40.0;
  const Stage2Score score = scoreCandidates(TuningCases(s.plant, s.scenarios), {s.high}, run, horizon, pool).front();
  ASSERT_TRUE(score.complete);
  ASSERT_TRUE(score.converged);
  const double worst = std::max(plainConvergenceTime(s, s.scenarios[0], horizon, run.tolerance),
                                plainConvergenceTime(s, s.scenarios[1], horizon, run.tolerance));
  EXPECT_DOUBLE_EQ(*score.worst_time, worst);

  // A cut-off past the worst t_c changes nothing; one before it cuts, and scores above it.
  run.converge_by = worst + 0.5;
  EXPECT_DOUBLE_EQ(scoreCandidates(TuningCases(s.plant, s.scenarios), {s.high}, run, horizon, pool).front().value, worst);
  run.converge_by = worst - 0.5;
  const Stage2Score cut = scoreCandidates(TuningCases(s.plant, s.scenarios), {s.high}, run, horizon, pool).front();
  EXPECT_FALSE(cut.converged);
  EXPECT_GT(cut.value, worst - 0.5);
}

TEST(Stage2Score, RunsPastTheCpuDeadlineLeaveTheCandidateIncomplete) {
  const Seed s;
  ThreadPool pool(2);
  for (const bool limited : {false, true}) {
    RunSettings run;
    if (limited) run.limits.torque = Eigen::Vector3d::Constant(1000.0);
    const auto scores = scoreCandidates(TuningCases(s.plant, s.scenarios), {s.high, s.high}, run, 10.0, pool, -1.0);
    ASSERT_EQ(scores.size(), 2u);
    for (const Stage2Score& score : scores) {
      EXPECT_FALSE(score.complete);
      EXPECT_FALSE(score.converged);
      EXPECT_EQ(score.value, std::numeric_limits<double>::infinity());
    }
  }
}

}  // namespace
}  // namespace ejtune
