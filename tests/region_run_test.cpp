// runRegion on the seed arm with the simulated verdict: verdicts agree with their margins and
// with a direct simulation, the regions are built, and an interrupted run resumes to the same
// result without redoing a finished point.
#include <gtest/gtest.h>

#include <atomic>
#include <numbers>
#include <set>

#include "controller/iterative_controller.hpp"
#include "reports/region_report.hpp"
#include "reports/seed_scenarios.hpp"

namespace ejtune {
namespace {

RegionBase mediumBase() {
  RegionBase base;
  base.arm = seedArm((Eigen::VectorXd(3) << 2100, 4500, 1500).finished());
  base.set.gains = {Eigen::VectorXd::Constant(3, 200), Eigen::VectorXd::Constant(3, 150), 0.3};
  base.q_initial = (Eigen::VectorXd(3) << -std::numbers::pi / 2, 0, 0).finished();
  base.q_desired = (Eigen::VectorXd(3) << 0, 0, 0).finished();
  base.simulation.duration = 18.0;
  return base;
}

RegionOptions smallPlane() {
  RegionOptions o;
  o.x = {RegionAxisName::stiffness_scale, 0.2, 4.0};
  o.y = {RegionAxisName::kp_scale, 0.5, 4.0};
  o.resolution = 9;
  o.coarse = 4;
  o.threads = 2;
  return o;
}

TEST(RegionRun, SimulatedVerdictsMatchTheirMarginsAndADirectRun) {
  const RegionBase base = mediumBase();
  const RegionResult r = runRegion(base, smallPlane());
  ASSERT_FALSE(r.interrupted);
  ASSERT_GE(r.samples.size(), 16u);
  EXPECT_EQ(r.full_grid, 81);
  EXPECT_EQ(r.simulations, r.simulations_run);
  int converged = 0;
  for (const auto& s : r.samples) {
    ASSERT_TRUE(s.simulated);
    EXPECT_EQ(s.simulated->converged, s.simulated->margin > 0.0);
    EXPECT_EQ(s.simulated->converged, s.simulated->tail_error <= base.simulation.tolerance) << s.x << " " << s.y;
    converged += s.simulated->converged;
  }
  EXPECT_GT(converged, 0);
  EXPECT_LT(converged, static_cast<int>(r.samples.size()));
  EXPECT_TRUE(r.simulated.evaluated);
  EXPECT_GT(r.simulated.area, 0.0);
  EXPECT_LT(r.simulated.area, r.domain_area);
  EXPECT_NEAR(r.domain_area, 3.8 * 3.5, 1e-12);
  EXPECT_FALSE(r.theory.evaluated);

  // One sample against its own simulation, set up here from the axis values.
  const RegionSample& s = r.samples[r.samples.size() / 2];
  const Arm arm = base.arm.withStiffness(base.arm.drives.stiffness * s.x);
  IterativeGains gains = base.set.gains;
  gains.kp *= s.y;
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  IterativeController controller(gains, base.q_desired);
  SimulationOptions options = base.simulation;
  const SimulationResult run = simulate(plant, controller, plant.restingState(base.q_initial), base.q_desired, options);
  EXPECT_EQ(run.converged, s.simulated->converged);
  EXPECT_DOUBLE_EQ(run.final_error, s.simulated->final_error);
}

TEST(RegionRun, InterruptedRunResumesWithoutRedoingPoints) {
  const RegionBase base = mediumBase();
  const RegionResult full = runRegion(base, smallPlane());

  std::atomic<bool> cancel{false};
  std::vector<RegionSample> kept;
  RegionOptions first = smallPlane();
  first.cancel = &cancel;
  first.on_sample = [&](const RegionSample& s) {
    kept.push_back(s);
    if (kept.size() == 10) cancel = true;  // Ctrl-C
  };
  const RegionResult cut = runRegion(base, first);
  ASSERT_TRUE(cut.interrupted);
  ASSERT_GE(kept.size(), 10u);

  RegionOptions second = smallPlane();
  second.resumed = kept;
  std::set<LatticeIndex> redone;
  std::set<LatticeIndex> finished;
  for (const auto& s : kept) finished.insert(s.index);
  second.on_sample = [&](const RegionSample& s) {
    if (finished.count(s.index)) redone.insert(s.index);
  };
  const RegionResult resumed = runRegion(base, second);
  ASSERT_FALSE(resumed.interrupted);
  EXPECT_TRUE(redone.empty());
  EXPECT_EQ(resumed.simulations_reused, static_cast<int>(kept.size()));
  EXPECT_EQ(resumed.simulations, full.simulations);
  EXPECT_EQ(resumed.samples.size(), full.samples.size());
  EXPECT_NEAR(resumed.simulated.area, full.simulated.area, 1e-12);
}

}  // namespace
}  // namespace ejtune
