// Speed of spatial arms (the elastic LBR iiwa 7, arms/iiwa7.yaml): the rigid-body terms, the
// plant's right-hand side, the Hessian enclosure the certified α calls per box, and a 2-s run
// of the iterative scheme through analysis/simulator.hpp at the simulator's default tolerances.
#include <benchmark/benchmark.h>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace {

using namespace ejtune;

const Arm& iiwa() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/iiwa7.yaml");
  return arm;
}

Eigen::VectorXd configuration() {
  return (Eigen::VectorXd(7) << 0.3, 0.8, -0.4, -1.2, 0.5, 0.9, -0.2).finished();
}

void BM_IiwaMassMatrixAndBias(benchmark::State& state) {
  const RigidBodyModel& model = *iiwa().rigid;
  const Eigen::VectorXd q = configuration();
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  MatN M(7, 7);
  VecN bias(7);
  for (auto _ : state) {
    model.massMatrixAndBias(q, qd, M, bias);
    benchmark::DoNotOptimize(M.data());
    benchmark::DoNotOptimize(bias.data());
  }
}
BENCHMARK(BM_IiwaMassMatrixAndBias);

void BM_IiwaGravityJacobian(benchmark::State& state) {
  const RigidBodyModel& model = *iiwa().rigid;
  const Eigen::VectorXd q = configuration();
  MatN G(7, 7);
  for (auto _ : state) {
    model.gravityJacobian(q, G);
    benchmark::DoNotOptimize(G.data());
  }
}
BENCHMARK(BM_IiwaGravityJacobian);

void BM_IiwaHessianEnclosure(benchmark::State& state) {
  const RigidBodyModel& model = *iiwa().rigid;
  const Eigen::VectorXd lower = configuration().array() - 0.01, upper = configuration().array() + 0.01;
  MatN center(7, 7), radius(7, 7);
  for (auto _ : state) {
    model.gravityJacobianEnclosure(lower, upper, center, radius);
    benchmark::DoNotOptimize(radius.data());
  }
}
BENCHMARK(BM_IiwaHessianEnclosure);

void BM_IiwaRightHandSide(benchmark::State& state) {
  const ElasticJointPlant plant(iiwa(), DriveModel::reduced);
  Eigen::VectorXd x = plant.restingState(configuration());
  x.segment(14, 7) = Eigen::VectorXd::LinSpaced(7, -1.0, 1.0);
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(7, 10.0, -5.0);
  Eigen::VectorXd dx(28);
  for (auto _ : state) {
    plant.derivatives(x.data(), u.data(), dx.data());
    benchmark::DoNotOptimize(dx.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_IiwaRightHandSide);

// From rest at q0 to q_d, the iterative scheme with K_P = 200, K_D = 50, β = 0.3 (conditions
// (b) and (d) hold with α ≈ 58.5), an update every 0.5 s.
void BM_Iiwa2sIterative(benchmark::State& state) {
  const ElasticJointPlant plant(iiwa(), DriveModel::reduced);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  const Eigen::VectorXd qd = configuration();
  const IterativeGains gains{Eigen::VectorXd::Constant(7, 200.0), Eigen::VectorXd::Constant(7, 50.0), 0.3};
  SimulationOptions options;
  options.duration = 2.0;
  options.trigger.period = 0.5;
  long steps = 0;
  double error = 0.0;
  for (auto _ : state) {
    IterativeController controller(gains, qd);
    const SimulationResult r = simulate(plant, controller, plant.restingState(q0), qd, options);
    steps = r.steps;
    error = r.final_error;
    benchmark::DoNotOptimize(r.final_error);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["final_error"] = error;
}
BENCHMARK(BM_Iiwa2sIterative)->Unit(benchmark::kMillisecond);

}  // namespace
