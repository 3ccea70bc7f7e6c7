// What a long run keeps (issue 25: a horizon of 1e5 s with --out kept every accepted step, and
// region kept every point's whole series for the error over its last window): the series is
// thinned evenly past SimulationOptions::max_series_points, and the tail error needs no series.
// Oracles: the same run with the series kept whole.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "analysis/simulator.hpp"
#include "controller/iterative_controller.hpp"
#include "model/arm.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;
const Eigen::Vector3d kQ0(-kPi / 2, 0, 0), kQd(kPi / 4, 0, kPi / 2);

SimulationResult seedRun(const SimulationOptions& options) {
  const Arm arm = makePlanarArm("seed",
                                {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                 {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                                9.81, Eigen::Vector3d(14210, 29800, 13500), Eigen::Vector3d::Ones());
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  IterativeController controller({Eigen::Vector3d(600, 500, 400), Eigen::Vector3d(200, 200, 200), 0.47}, kQd);
  return simulate(plant, controller, plant.restingState(kQ0), kQd, options);
}

SimulationOptions seedOptions() {
  SimulationOptions o;
  o.duration = 20.0;
  o.trigger.kind = UpdateTrigger::Kind::timer;
  o.trigger.period = 3.0;
  o.record_series = true;
  return o;
}

TEST(SimulatorMemory, ALongSeriesIsThinnedEvenlyToItsCap) {
  const SimulationResult whole = seedRun(seedOptions());
  ASSERT_GT(whole.series.time.size(), 1000u);
  EXPECT_EQ(whole.series.stride, 1);
  SimulationOptions capped = seedOptions();
  capped.max_series_points = 200;
  const SimulationResult thin = seedRun(capped);
  // The same run (the series is only kept), its samples every stride-th of the whole one's.
  EXPECT_EQ(thin.steps, whole.steps);
  EXPECT_EQ(thin.final_q, whole.final_q);
  const long stride = thin.series.stride;
  EXPECT_GE(stride, static_cast<long>(whole.series.time.size() / 200));
  ASSERT_LE(thin.series.time.size(), 200u);
  EXPECT_GE(thin.series.time.size(), 100u);  // halved no more often than needed
  for (std::size_t k = 0; k < thin.series.time.size(); ++k) {
    ASSERT_EQ(thin.series.time[k], whole.series.time[k * stride]) << k;
    ASSERT_EQ(thin.series.state[k], whole.series.state[k * stride]) << k;
    ASSERT_EQ(thin.series.torque[k], whole.series.torque[k * stride]) << k;
  }
  EXPECT_GT(thin.series.time.back(), whole.series.time.back() - stride * 0.05);  // reaches the end
}

TEST(SimulatorMemory, TheTailErrorIsTheSeriesOwnWithoutTheSeries) {
  const SimulationResult whole = seedRun(seedOptions());
  SimulationOptions tail = seedOptions();
  tail.record_series = false;
  tail.tail_window = 6.0;
  const SimulationResult run = seedRun(tail);
  EXPECT_TRUE(run.series.time.empty());
  EXPECT_LT(run.tail.size(), whole.series.time.size() / 2);  // only what can still be a maximum
  for (const double window : {6.0, 3.0, 0.5, 0.0}) {
    const double from = run.final_time - window;
    double expected = 0.0;
    for (std::size_t k = 0; k < whole.series.time.size(); ++k)
      if (whole.series.time[k] >= from)
        expected = std::max(expected, (whole.series.state[k].head(3) - kQd).cwiseAbs().maxCoeff());
    EXPECT_EQ(run.tailError(from), expected) << window;
  }
}

}  // namespace
}  // namespace ejtune
