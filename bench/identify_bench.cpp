// identify (issue 24): the fit of a 20-pose iiwa log (100 samples per pose, as a 1-kHz logger
// gives in 0.1 s) and the D-optimal plan of 12 poses from 2000 candidates.
#include <benchmark/benchmark.h>

#include <random>

#include "analysis/identification.hpp"
#include "analysis/pose_plan.hpp"
#include "model/arm_file.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

Arm iiwa() { return loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/arms/iiwa7.yaml"); }

// A log from the arm's own model with a payload and noise: the fit's cost does not depend on who
// made the data (the tests use the independent generator for correctness).
RestLog syntheticLog(const Arm& arm, int poses, int samples) {
  Arm carrier = arm;
  carrier.uncertainty.payload = PayloadUncertainty{2.5, 2.5, Eigen::Vector3d(0.05, 0.03, 0.08)};
  PlantParameters p = PlantParameters::nominal(arm.dof());
  p.payload_mass = 2.5;
  const Arm plant = plantFor(carrier, p);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int n = arm.dof(), rows = poses * samples;
  Eigen::MatrixXd q(rows, n), theta(rows, n), u(rows, n);
  std::vector<std::string> labels;
  Eigen::VectorXd pose(n), g(n);
  for (int r = 0; r < rows; ++r) {
    if (r % samples == 0) {
      for (int j = 0; j < n; ++j) pose[j] = angle(rng);
      plant.rigid->gravity(pose, g);
    }
    for (int j = 0; j < n; ++j) {
      q(r, j) = pose[j] + 1e-5 * noise(rng);
      theta(r, j) = pose[j] + g[j] / arm.drives.stiffness[j] + 1e-5 * noise(rng);
      u(r, j) = g[j] + 0.05 * noise(rng);
    }
    labels.push_back(std::to_string(r / samples));
  }
  return restLogFromSamples(q, theta, u, labels, "bench");
}

void BM_IdentifyIiwa20Poses(benchmark::State& state) {
  const Arm arm = iiwa();
  const RestLog log = syntheticLog(arm, 20, 100);
  for (auto _ : state) benchmark::DoNotOptimize(identify(arm, log));
}
BENCHMARK(BM_IdentifyIiwa20Poses)->Unit(benchmark::kMillisecond);

void BM_PlanIiwa12Poses(benchmark::State& state) {
  const Arm arm = iiwa();
  PosePlanOptions options;
  options.poses = 12;
  for (auto _ : state) benchmark::DoNotOptimize(planRestPoses(arm, options));
}
BENCHMARK(BM_PlanIiwa12Poses)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ejtune
