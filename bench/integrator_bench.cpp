// Cost of the simulator's integrators at the same update errors (issue 11, item 5): a 10-s run of
// the iterative scheme on the elastic LBR iiwa 7 (arms/iiwa7.yaml), where the light wrist links'
// elastic modes (up to |λ| ≈ 2400 rad/s) bound an explicit method's step, and the seed "high"
// 12-s run (SPEC §7), which is accuracy-bound, to show no regression there.
//
// iiwa run (the tune scenario style): from rest at q = 0 to q_d = (0.3, 0.8, −0.4, −1.2, 0.5, 0.9,
// −0.2), K_P = K, K_D = 2√(K_P B), β = 0.3, timer T = 1.5 s, ramp 0.5 s, reduced model, no
// actuator limit (iiwaSaturated: the URDF's torque limits).
//
// Counters per run: steps, rejected (attempts the error control threw away), evaluations (of the
// closed-loop right-hand side, including dop853's Jacobian at each restart), and the largest
// difference from Odeint's RKF78 at rtol = atol = 1e-12 of the per-update q (‖·‖∞) and error
// values (update_diff) and of t_c (tc_diff). Wall time is noisy on a shared machine; for
// instruction counts run one case under callgrind, e.g.
//   valgrind --tool=callgrind --toggle-collect='ejtune::simulate*' build/bench/integrator_bench
//     --benchmark_filter='iiwa/dop853/1e-6$' --benchmark_min_time=0.01     (one line)
// with EJTUNE_BENCH_NO_REFERENCE=1 (the reference run is then skipped, its counters are NaN) and
// divide the inclusive count of ejtune::simulate by its calls.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace {

using namespace ejtune;

// Counts the controller's torque evaluations: one per right-hand side, plus the simulator's own
// calls (at the start, after every accepted step and at every update), which are subtracted.
class CountingController final : public Controller {
 public:
  explicit CountingController(Controller& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  int integratorStates() const override { return inner_.integratorStates(); }
  void start(double t0, const double* x) override { inner_.start(t0, x); }
  void torque(double t, const double* x, const double* z, double* u) const override {
    ++calls;
    inner_.torque(t, x, z, u);
  }
  void integratorDerivative(double t, const double* x, const double* z, double* dz) const override {
    inner_.integratorDerivative(t, x, z, dz);
  }
  bool learns() const override { return inner_.learns(); }
  void update(double t, const double* x) override { inner_.update(t, x); }
  Eigen::VectorXd feedForward() const override { return inner_.feedForward(); }
  Eigen::VectorXd motorReference() const override { return inner_.motorReference(); }
  mutable long calls = 0;

 private:
  Controller& inner_;
};

struct Scenario {
  const ElasticJointPlant* plant;
  IterativeGains gains;
  Eigen::VectorXd q0, qd;
  double ramp, period, duration;
  Eigen::VectorXd torque_limit = {};  ///< empty: no saturation
};

struct Run {
  SimulationResult result;
  long evaluations;
};

Run simulateScenario(const Scenario& s, Integrator integrator, double tolerance) {
  IterativeController iterative(s.gains, s.qd, s.ramp);
  CountingController controller(iterative);
  SimulationOptions options;
  options.duration = s.duration;
  options.trigger.period = s.period;
  options.integrator = integrator;
  options.absolute_tolerance = options.relative_tolerance = tolerance;
  options.torque_limit = s.torque_limit;
  Run run{simulate(*s.plant, controller, s.plant->restingState(s.q0), s.qd, options), 0};
  run.evaluations = controller.calls - 1 - run.result.steps - static_cast<long>(run.result.updates.size());
  return run;
}

const Scenario& iiwaScenario() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/iiwa7.yaml");
  static const ElasticJointPlant plant(arm, DriveModel::reduced);
  static const Scenario scenario = [] {
    const Eigen::VectorXd K = plant.stiffness(), B = plant.drives().rotor_inertia;
    return Scenario{&plant, IterativeGains{K, 2.0 * K.cwiseProduct(B).cwiseSqrt(), 0.3},
                    Eigen::VectorXd::Zero(7),
                    (Eigen::VectorXd(7) << 0.3, 0.8, -0.4, -1.2, 0.5, 0.9, -0.2).finished(), 0.5, 1.5, 10.0};
  }();
  return scenario;
}

// The same run with the motors saturating at the URDF's efforts (176, 176, 110, 110, 110, 40,
// 40 Nm): the clamp makes the right-hand side's derivative jump, which the error control of
// either stepper has to resolve.
const Scenario& iiwaSaturatedScenario() {
  static const Scenario scenario = [] {
    static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/iiwa7.yaml");
    Scenario s = iiwaScenario();
    s.torque_limit = arm.actuator_limits.torque;
    return s;
  }();
  return scenario;
}

const Scenario& seedScenario() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  static const ElasticJointPlant plant(arm, DriveModel::reduced);
  static const Scenario scenario{&plant,
                                 IterativeGains{Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47},
                                 Eigen::Vector3d(-M_PI / 2, 0, 0), Eigen::Vector3d(M_PI / 4, 0, M_PI / 2), 0.0,
                                 3.0, 12.0};
  return scenario;
}

void BM_Simulate(benchmark::State& state, const Scenario& (*scenario)(), Integrator integrator,
                 double tolerance) {
  const Scenario& s = scenario();
  static std::map<const Scenario*, SimulationResult> references;
  const bool compare = std::getenv("EJTUNE_BENCH_NO_REFERENCE") == nullptr;
  if (compare && !references.count(&s)) references[&s] = simulateScenario(s, Integrator::rkf78, 1e-12).result;
  const SimulationResult& reference = references[&s];
  Run run;
  for (auto _ : state) {
    run = simulateScenario(s, integrator, tolerance);
    benchmark::DoNotOptimize(run.result.final_error);
  }
  double update_diff = 0.0;
  for (std::size_t i = 0; i < run.result.updates.size() && i < reference.updates.size(); ++i)
    update_diff = std::max({update_diff, (run.result.updates[i].q - reference.updates[i].q).cwiseAbs().maxCoeff(),
                            std::abs(run.result.updates[i].error - reference.updates[i].error)});
  if (run.result.updates.size() != reference.updates.size()) update_diff = INFINITY;
  if (!compare) update_diff = NAN;
  state.counters["steps"] = static_cast<double>(run.result.steps);
  state.counters["rejected"] = static_cast<double>(run.result.rejected_steps);
  state.counters["evaluations"] = static_cast<double>(run.evaluations);
  state.counters["update_diff"] = update_diff;
  state.counters["tc_diff"] = run.result.convergence_time && reference.convergence_time
                                  ? std::abs(*run.result.convergence_time - *reference.convergence_time)
                                  : (compare ? INFINITY : NAN);
}

#define EJTUNE_INTEGRATOR_BENCH(scenario, integrator, tolerance)                                  \
  BENCHMARK_CAPTURE(BM_Simulate, scenario/integrator/tolerance, scenario##Scenario, Integrator::integrator, \
                    tolerance)                                                                      \
      ->Unit(benchmark::kMillisecond)

// Today's integrator at the verification (1e-9) and stage-2 (1e-6) tolerances, and dop853 at the
// same and the next tolerance, to read off the cost at equal update_diff.
EJTUNE_INTEGRATOR_BENCH(iiwa, rkf78, 1e-9);
EJTUNE_INTEGRATOR_BENCH(iiwa, dop853, 1e-9);
EJTUNE_INTEGRATOR_BENCH(iiwa, dop853, 1e-10);
EJTUNE_INTEGRATOR_BENCH(iiwa, rkf78, 1e-8);
EJTUNE_INTEGRATOR_BENCH(iiwa, rkf78, 1e-6);
EJTUNE_INTEGRATOR_BENCH(iiwa, dop853, 1e-6);
EJTUNE_INTEGRATOR_BENCH(iiwa, dop853, 1e-7);
EJTUNE_INTEGRATOR_BENCH(iiwaSaturated, rkf78, 1e-6);
EJTUNE_INTEGRATOR_BENCH(iiwaSaturated, dop853, 1e-6);
EJTUNE_INTEGRATOR_BENCH(seed, rkf78, 1e-9);
EJTUNE_INTEGRATOR_BENCH(seed, dop853, 1e-9);
EJTUNE_INTEGRATOR_BENCH(seed, rkf78, 1e-6);
EJTUNE_INTEGRATOR_BENCH(seed, dop853, 1e-6);

}  // namespace
