// What the tuner pays per candidate: ρ_local, the condition margins, one static iteration, and
// the global gain estimate (seed arm, "medium" gains, q_d = (π/4, 0, π/2)).
#include <benchmark/benchmark.h>

#include <cmath>

#include "analysis/conditions.hpp"
#include "analysis/static_map.hpp"
#include "analysis/static_map_gain.hpp"
#include "model/arm_file.hpp"

namespace {

using namespace ejtune;

const Arm& seedMedium() {
  static const Arm arm = loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/arms/seed-3r.yaml")
                             .withStiffness(Eigen::Vector3d(2100, 4500, 1500));
  return arm;
}
const IterativeGains kGains{Eigen::Vector3d::Constant(200), Eigen::Vector3d::Constant(150), 0.3};
const Eigen::VectorXd kQd = Eigen::Vector3d(M_PI / 4, 0, M_PI / 2);

void BM_RhoLocal(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(rhoLocal(seedMedium(), kGains, kQd));
}
BENCHMARK(BM_RhoLocal);

void BM_ConditionMargins(benchmark::State& state) {
  const Eigen::VectorXd& K = seedMedium().drives.stiffness;
  for (auto _ : state) benchmark::DoNotOptimize(conditionMargins(K, kGains.kp, kGains.beta, 5.0, 339.4365));
}
BENCHMARK(BM_ConditionMargins);

void BM_IterationEquilibrium(benchmark::State& state) {
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(3);
  for (auto _ : state)
    benchmark::DoNotOptimize(solveIterationEquilibrium(seedMedium(), kGains, kQd, u, kQd, 339.4365).q);
}
BENCHMARK(BM_IterationEquilibrium);

void BM_GlobalGain(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(estimateGlobalGain(seedMedium(), kGains, 339.4365).estimate);
}
BENCHMARK(BM_GlobalGain)->Unit(benchmark::kMillisecond);

}  // namespace
