// Speed of what `ejtune tune` repeats: the stage-1 surrogate (finite-dwell map with and without
// a ramp, the settle model with ρ_local), one stage-2 candidate in the full simulator, and a
// whole stage 1 (Ipopt) on the seed scenario. Seed arm, medium stiffness (SPEC §7).
#include <benchmark/benchmark.h>

#include "analysis/static_map.hpp"
#include "model/arm_file.hpp"
#include "tuner/stage1_ipopt.hpp"
#include "tuner/stage2_nlopt.hpp"
#include "tuner/surrogate.hpp"

namespace {

using namespace ejtune;

const Arm& mediumArm() {
  static const Arm arm =
      loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(Eigen::Vector3d(2100, 4500, 1500));
  return arm;
}

const ElasticJointPlant& plant() {
  static const ElasticJointPlant p(mediumArm(), DriveModel::reduced);
  return p;
}

Surrogate makeSurrogate(SurrogateKind kind) {
  const Arm& arm = mediumArm();
  return Surrogate(plant(), {seedScenario()}, 1e-3, kind,
                   [&arm](const IterativeGains& g, const Eigen::VectorXd& qd) { return rhoLocal(arm, g, qd); });
}

const SurrogateGains kGains{Eigen::Vector3d::Constant(1600), Eigen::Vector3d::Constant(400), 1.5, 0.0};

void BM_SurrogateDwellStep(benchmark::State& state) {
  const Surrogate s = makeSurrogate(SurrogateKind::dwell);
  for (auto _ : state) benchmark::DoNotOptimize(s.objective(kGains));
}
BENCHMARK(BM_SurrogateDwellStep)->Unit(benchmark::kMicrosecond);

void BM_SurrogateDwellRamp(benchmark::State& state) {
  const Surrogate s = makeSurrogate(SurrogateKind::dwell);
  SurrogateGains g = kGains;
  g.ramp = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(s.objective(g));
}
BENCHMARK(BM_SurrogateDwellRamp)->Unit(benchmark::kMicrosecond);

void BM_SurrogateSettle(benchmark::State& state) {
  const Surrogate s = makeSurrogate(SurrogateKind::settle);
  for (auto _ : state) benchmark::DoNotOptimize(s.objective(kGains));
}
BENCHMARK(BM_SurrogateSettle)->Unit(benchmark::kMicrosecond);

void BM_Stage2Candidate(benchmark::State& state) {
  ThreadPool pool(1);
  Candidate c{Eigen::Vector3d::Constant(1600), Eigen::Vector3d::Constant(400), {}, 0.0, {}};
  c.trigger.period = 1.5;
  RunSettings run;
  for (auto _ : state)
    benchmark::DoNotOptimize(scoreCandidate(TuningCases(plant(), {seedScenario()}), c, run, 15.0, false, pool).value);
}
BENCHMARK(BM_Stage2Candidate)->Unit(benchmark::kMillisecond);

void BM_Stage1Strict(benchmark::State& state) {
  const Surrogate s = makeSurrogate(SurrogateKind::dwell);
  Stage1Options o;
  o.alpha = 339.44;
  o.stiffness = mediumArm().drives.stiffness;
  o.rotor_inertia = mediumArm().drives.rotor_inertia;
  o.bounds = resolveBounds({}, o.stiffness, o.rotor_inertia);
  long evaluations = 0;
  for (auto _ : state) evaluations = runStage1(s, o).evaluations;
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_Stage1Strict)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
