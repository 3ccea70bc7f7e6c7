// Cost of one sample of the deployable controller, IterativeController::step() (SPEC §10 "The
// controller on the robot": fixed work, no allocation; target ≤ 1 µs a call at 1 kHz).
//
// 7 joints (the LBR iiwa 7's count), the settings of a 1-kHz robot loop: rate 1000 Hz, either
// trigger with T = 1.5 s, a 0.5-s ramp, and in the "full" case everything a robot may switch on
// besides: a speed-limited ramp, a 30-Hz velocity low-pass and a torque limit that saturates.
// The measured positions come from a table precomputed outside the timed loop (a slow motion, so
// the trigger's velocity test runs every sample), and time advances one sample per call, so
// updates happen at their natural rate (one per ~1500 calls) and are part of the average.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "controller/iterative_controller.hpp"

namespace {

using namespace ejtune;

constexpr int kJoints = 7;
constexpr int kTable = 4096;  // samples of measured positions, cycled

struct Measurements {
  Eigen::MatrixXd theta, q;  // kJoints × kTable, column k: the sample's θ̃, q̃
  Measurements() : theta(kJoints, kTable), q(kJoints, kTable) {
    for (int k = 0; k < kTable; ++k)
      for (int j = 0; j < kJoints; ++j) {
        theta(j, k) = 0.4 * std::sin(2.0 * std::numbers::pi * k / kTable + j);
        q(j, k) = theta(j, k) - 1e-3 * (j + 1);
      }
  }
};

IterativeController makeController(bool full) {
  IterativeGains gains{Eigen::VectorXd::LinSpaced(kJoints, 15000.0, 5000.0) * 0.3,
                       Eigen::VectorXd::LinSpaced(kJoints, 120.0, 30.0), 0.3};
  const Eigen::VectorXd qd = Eigen::VectorXd::LinSpaced(kJoints, 0.8, -0.5);
  IterativeController controller(gains, qd, 0.5, full ? Eigen::VectorXd::Constant(kJoints, 1.0) : Eigen::VectorXd());
  UpdateTrigger trigger;
  trigger.kind = UpdateTrigger::Kind::either;
  trigger.period = 1.5;
  trigger.threshold = 1e-3;
  trigger.min_dwell = 0.5;
  Sampling sampling;
  sampling.rate = 1000.0;
  sampling.velocity_filter = full ? 30.0 : 0.0;
  controller.setSampled(trigger, sampling, full ? Eigen::VectorXd::Constant(kJoints, 150.0) : Eigen::VectorXd());
  return controller;
}

void run(benchmark::State& state, bool full) {
  static const Measurements m;
  IterativeController controller = makeController(full);
  long k = 0, updates = 0;
  for (auto _ : state) {
    const int column = static_cast<int>(k % kTable);
    const Eigen::VectorXd& u = controller.step(static_cast<double>(k) / 1000.0, m.theta.col(column), m.q.col(column));
    benchmark::DoNotOptimize(u.data());
    updates += controller.updated();
    ++k;
  }
  state.counters["updates"] = static_cast<double>(updates);  // Time is per call: one step()
}

// A ramp, the either trigger, no filter, no limits.
void BM_ControllerStep7(benchmark::State& state) { run(state, false); }
// ... plus a speed-limited ramp, a velocity filter and a saturating torque limit.
void BM_ControllerStep7Full(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_ControllerStep7);
BENCHMARK(BM_ControllerStep7Full);

}  // namespace
