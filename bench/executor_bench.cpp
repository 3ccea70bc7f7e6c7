// The task executor (parallel/task_executor.hpp): what dealing a task costs, and how a batch of
// simulations scales with threads and with MPI ranks. Alone it measures threads; under
// `mpirun -n N executor_bench` the same benchmarks run on N ranks (label ranks=N), every rank in
// step: the iteration counts are fixed, since each iteration is a collective batch.
//   task_overhead/T:  1000 empty tasks a batch; time per task = the executor's overhead
//                     (dealing, gathering, and with ranks the messages and the batch broadcast).
//   sleep_batch/T:    200 tasks of a 1-ms sleep a batch: (time − ideal) / 200 is the latency a task
//                     adds, measurable on a machine shared with other work (they need no CPU).
//   seed_batch/T:     48 simulations of the seed "high" 12-s run (SPEC §7) a batch, wall time;
//                     the speed-up from T = 1 (or 1 rank) is the scaling.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"
#include "parallel/task_executor.hpp"

namespace {

using namespace ejtune;

const TaskCodec<double> kDoubleCodec{
    [](const double& v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); },
    [](const std::string& s) {
      double v;
      std::memcpy(&v, s.data(), sizeof v);
      return v;
    }};

void label(benchmark::State& state, std::size_t tasks) {
  state.SetLabel("ranks=" + std::to_string(processRanks()));
  state.counters["per_task"] = benchmark::Counter(static_cast<double>(tasks) * static_cast<double>(state.iterations()),
                                                  benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_TaskOverhead(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  TaskExecutor executor(pool);
  constexpr std::size_t kTasks = 1000;
  for (auto _ : state) {
    const auto r = executor.run<double>(
        kTasks, [](std::size_t k) -> std::optional<double> { return static_cast<double>(k); }, kDoubleCodec);
    benchmark::DoNotOptimize(r.data());
  }
  label(state, kTasks);
}
BENCHMARK(BM_TaskOverhead)->Name("task_overhead")->Arg(1)->Arg(2)->Iterations(50)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// 200 tasks that each sleep 1 ms a batch: they need no CPU, so even on a machine shared with other
// work the batch could take 200 ms / (ranks × threads); what it takes beyond that, per task, is
// the latency of dealing and gathering (with ranks: the messages, and rank 0's polling).
void BM_SleepBatch(benchmark::State& state) {
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  TaskExecutor executor(pool);
  constexpr std::size_t kTasks = 200;
  for (auto _ : state) {
    const auto r = executor.run<double>(
        kTasks,
        [&](std::size_t k) -> std::optional<double> {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
          return static_cast<double>(k);
        },
        kDoubleCodec);
    benchmark::DoNotOptimize(r.data());
  }
  label(state, kTasks);
  state.counters["ideal_ms"] = kTasks * 1.0 / (processRanks() * state.range(0));
}
BENCHMARK(BM_SleepBatch)->Name("sleep_batch")->Arg(1)->Arg(2)->Arg(4)->Iterations(10)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_SeedBatch(benchmark::State& state) {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  const IterativeGains gains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47};
  SimulationOptions options;
  options.duration = 12.0;
  options.trigger.period = 3.0;
  ThreadPool pool(static_cast<unsigned>(state.range(0)));
  TaskExecutor executor(pool);
  constexpr std::size_t kTasks = 48;
  for (auto _ : state) {
    const auto r = executor.run<double>(
        kTasks,
        [&](std::size_t) -> std::optional<double> {
          IterativeController controller(gains, qd);
          return simulate(plant, controller, plant.restingState(q0), qd, options).final_error;
        },
        kDoubleCodec);
    benchmark::DoNotOptimize(r.data());
  }
  label(state, kTasks);
}
BENCHMARK(BM_SeedBatch)->Name("seed_batch")->Arg(1)->Arg(2)->Iterations(5)->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  startMessagePassing(&argc, &argv);  // only under mpirun; every rank runs every benchmark
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  finishMessagePassing();
  return 0;
}
