// Verification's building blocks: the thread pool, one scenario with an adaptive horizon (against
// a single long simulate), the torque-limit bookkeeping and the summary's worst and mean times.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "tuner/verification.hpp"

namespace ejtune {
namespace {

TEST(ThreadPool, RunsEveryIndexOnceAndRethrows) {
  ThreadPool pool(3);
  EXPECT_EQ(pool.size(), 3u);
  std::vector<std::atomic<int>> hits(100);
  pool.parallelFor(hits.size(), [&](std::size_t k) { ++hits[k]; });
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  std::atomic<int> finished{0};
  EXPECT_THROW(pool.parallelFor(10,
                                [&](std::size_t k) {
                                  ++finished;
                                  if (k == 3) throw std::runtime_error("boom");
                                }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 10);  // the others still ran before the rethrow
}

struct Medium {
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(Eigen::Vector3d(2100, 4500, 1500));
  ElasticJointPlant plant{arm, DriveModel::reduced};
  GainSet seed_gains = [] {
    GainSet s;
    s.gains = {Eigen::Vector3d::Constant(200), Eigen::Vector3d::Constant(150), 0.3};
    s.trigger.period = 3.0;
    return s;
  }();
};

TEST(ScenarioRun, AdaptiveHorizonFindsWhatOneLongRunFinds) {
  const Medium m;
  const Scenario s = seedScenario();
  IterativeController controller(m.seed_gains.gains, s.qd);
  SimulationOptions options;
  options.trigger = m.seed_gains.trigger;
  options.duration = 60.0;
  const SimulationResult direct = simulate(m.plant, controller, m.plant.restingState(s.q0), s.qd, options);
  ASSERT_TRUE(direct.converged);

  RunSettings settings;
  settings.min_horizon = 10.0;
  const ScenarioOutcome o = runScenario(m.plant, m.seed_gains, s, settings);
  ASSERT_TRUE(o.converged);
  EXPECT_NEAR(*o.convergence_time, *direct.convergence_time, 1e-9);
  EXPECT_GE(o.horizon, *o.convergence_time + 6.0 - 1e-9);  // max(2T, 2 s) past t_c
  int iterations = 1;
  for (const auto& u : direct.updates) iterations += u.time <= *direct.convergence_time;
  EXPECT_EQ(o.iterations, iterations);
  EXPECT_EQ(o.peak_torque, direct.peak_torque);

  settings.max_horizon = 20.0;  // t_c ≈ 38 s is beyond it
  const ScenarioOutcome capped = runScenario(m.plant, m.seed_gains, s, settings);
  EXPECT_FALSE(capped.converged);
  EXPECT_DOUBLE_EQ(capped.horizon, 20.0);
}

TEST(ScenarioRun, TorqueLimitSaturatesAndIsReported) {
  const Medium m;
  RunSettings settings;
  settings.max_horizon = 12.0;
  settings.limits.torque = Eigen::Vector3d(1000, 1000, 1000);  // the step demands ~1571 Nm on joint 1
  const ScenarioOutcome o = runScenario(m.plant, m.seed_gains, seedScenario(), settings);
  EXPECT_FALSE(o.within_torque_limit);
  EXPECT_GT(o.peak_demanded_torque[0], 1000.0);
  EXPECT_LE(o.peak_torque[0], 1000.0 * (1 + 1e-12));
  settings.limits.torque = Eigen::Vector3d(2000, 2000, 2000);
  EXPECT_TRUE(runScenario(m.plant, m.seed_gains, seedScenario(), settings).within_torque_limit);
}

TEST(Verification, SummaryTimes) {
  std::vector<ScenarioOutcome> outcomes(3);
  for (int k = 0; k < 3; ++k) outcomes[k].converged = true, outcomes[k].convergence_time = 2.0 + k;
  outcomes[2].held_out = true;
  VerificationResult r;
  r.outcomes = outcomes;
  EXPECT_EQ(r.all().scenarios, 3);
  EXPECT_DOUBLE_EQ(*r.all().worst_time, 4.0);
  EXPECT_DOUBLE_EQ(*r.all().mean_time, 3.0);
  EXPECT_DOUBLE_EQ(*r.tuning().worst_time, 3.0);
  EXPECT_EQ(r.heldOut().scenarios, 1);
  r.outcomes[1].converged = false;
  r.outcomes[1].convergence_time.reset();
  EXPECT_FALSE(r.all().worst_time);  // no finite worst case when one failed
  EXPECT_EQ(r.all().converged, 2);
  const nlohmann::json j = r.toJson();
  EXPECT_TRUE(j["worst_time"].is_null());
  EXPECT_EQ(j["per_scenario"].size(), 3u);
  EXPECT_FALSE(j["all_converged"].get<bool>());
}

TEST(Verification, ParallelRunsMatchSerialOnes) {
  const Medium m;
  const auto held = randomScenarios(m.arm, 3, 5);
  VerificationOptions options;
  options.run.max_horizon = 60.0;
  ThreadPool pool(2);
  const VerificationResult r = verifyGains(m.plant, m.seed_gains, {seedScenario()}, held, options, pool);
  ASSERT_EQ(r.outcomes.size(), 4u);
  EXPECT_FALSE(r.outcomes[0].held_out);
  for (int k = 1; k < 4; ++k) EXPECT_TRUE(r.outcomes[k].held_out);
  for (int k = 0; k < 4; ++k) {
    const Scenario& s = k == 0 ? seedScenario() : held[k - 1];
    const ScenarioOutcome serial = runScenario(m.plant, m.seed_gains, s, options.run);
    EXPECT_EQ(serial.converged, r.outcomes[k].converged);
    EXPECT_EQ(serial.convergence_time, r.outcomes[k].convergence_time);
    EXPECT_EQ(serial.peak_torque, r.outcomes[k].peak_torque);
  }
}

}  // namespace
}  // namespace ejtune
