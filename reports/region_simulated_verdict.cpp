// The simulated verdict of region_verdicts.hpp: one full closed-loop run per point.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "controller/iterative_controller.hpp"
#include "reports/region_verdicts.hpp"

namespace ejtune {

nlohmann::json SimulatedVerdict::toJson() const {
  nlohmann::json j = RunConvergence::toJson();
  j["tail_error"] = tail_error;
  j["margin"] = margin;
  j["seconds"] = seconds;
  return j;
}

double simulatedMargin(const SimulationResult& run, const Eigen::VectorXd& q_desired, double tolerance,
                       double settle_window, double* tail_error) {
  const TimeSeries& s = run.series;
  const int n = s.dof;
  const double from = run.final_time - settle_window;
  double tail = run.tailError(from);  // a run with a tail_window of settle_window keeps it
  for (size_t k = 0; k < s.time.size(); ++k)
    if (s.time[k] >= from) tail = std::max(tail, (s.state[k].head(n) - q_desired).cwiseAbs().maxCoeff());
  if (tail_error) *tail_error = tail;
  if (run.diverged || !std::isfinite(tail)) return -kMarginLimit;
  // The simulator's verdict decides the sign; the tail error only sizes the margin. The two
  // agree except when the last within-tolerance stretch starts a step after the window opens.
  double margin = tail > 0.0 ? std::log10(tolerance / tail) : kMarginLimit;
  margin = std::clamp(margin, -kMarginLimit, kMarginLimit);
  constexpr double kSmallest = 1e-3;
  if (run.converged) return std::max(margin, kSmallest);
  return std::min(margin, -kSmallest);
}

SimulationOptions pointSimulation(const RegionBase& base, const RegionSetting& setting) {
  SimulationOptions options = base.simulation;
  options.trigger = setting.set.trigger;
  options.sampling = setting.sampling;
  return options;
}

std::optional<SimulatedVerdict> simulatedVerdict(const RegionBase& base, const RegionSetting& setting,
                                                 const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  // An uncertain point: both corners, the verdict the worse of the two (a point converges when
  // every plant of its set does; the corners stand for the set, SPEC §5).
  std::optional<SimulatedVerdict> worst;
  for (const Arm& arm : pointPlants(base, setting)) {
    const ElasticJointPlant plant(arm, base.model);
    IterativeController controller = setting.set.controller(base.q_desired);
    SimulationOptions options = pointSimulation(base, setting);
    options.tail_window = settleWindow(options.trigger, true);  // the tail error, without the series
    options.cancel = cancel;
    const SimulationResult run = simulate(plant, controller, plant.restingState(base.q_initial), base.q_desired, options);
    if (cancel && cancel->load() && !run.diverged && run.final_time < options.duration) return std::nullopt;
    SimulatedVerdict v;
    v.record(run);
    v.margin = simulatedMargin(run, base.q_desired, options.tolerance, settleWindow(options.trigger, true), &v.tail_error);
    if (!worst || v.margin < worst->margin) worst = v;
  }
  worst->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return worst;
}

}  // namespace ejtune
