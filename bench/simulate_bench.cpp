// Speed of the foundation: the plant's right-hand side and the seed "high" 12-s run (SPEC §7).
#include <benchmark/benchmark.h>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace {

using namespace ejtune;

const Arm& seedArm() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  return arm;
}

void BM_RightHandSide(benchmark::State& state, DriveModel model) {
  const ElasticJointPlant plant(seedArm(), model);
  Eigen::VectorXd x = plant.restingState(Eigen::Vector3d(0.3, -0.2, 0.5));
  x.tail(6) << 0.1, -0.2, 0.3, 0.05, 0.0, -0.1;
  const Eigen::Vector3d u(10.0, -5.0, 2.0);
  Eigen::VectorXd dx(12);
  for (auto _ : state) {
    plant.derivatives(x.data(), u.data(), dx.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK_CAPTURE(BM_RightHandSide, reduced, DriveModel::reduced);
BENCHMARK_CAPTURE(BM_RightHandSide, complete, DriveModel::complete);

void BM_SeedHigh12s(benchmark::State& state) {
  const ElasticJointPlant plant(seedArm(), DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  IterativeGains gains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47};
  SimulationOptions options;
  options.duration = 12.0;
  options.trigger.period = 3.0;
  long steps = 0;
  for (auto _ : state) {
    IterativeController controller(gains, qd);
    const SimulationResult r = simulate(plant, controller, plant.restingState(q0), qd, options);
    steps = r.steps;
    benchmark::DoNotOptimize(r.final_error);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_SeedHigh12s)->Unit(benchmark::kMillisecond);

}  // namespace
