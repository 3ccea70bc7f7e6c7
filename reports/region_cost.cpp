#include "reports/region_cost.hpp"

#include <algorithm>
#include <cmath>

#include "reports/region_verdicts.hpp"


#include "analysis/run_plan.hpp"
#include "controller/iterative_controller.hpp"
#include "model/input_error.hpp"
#include "model/text_format.hpp"

namespace ejtune {

namespace {

// Points a region takes per first-round point, about: 233–332 for 81 on the seed's planes.
constexpr double kRefinementFactor = 4.0;

// Two significant digits: an estimate's precision.
std::string number(double value) { return formatNumber(value, 2); }

struct CornerCost {
  double steps = 0.0;  // least explicit steps of the dearest plant's run there (0: not stiff)
  std::string cause;
};

// The dearest stiff run at one setting, over the plants it is simulated on.
CornerCost cornerCost(const RegionBase& base, const RegionSetting& setting) {
  CornerCost cost;
  for (const Arm& arm : pointPlants(base, setting)) {
    const ElasticJointPlant plant(arm, base.model);
    IterativeController controller = setting.set.controller(base.q_desired);
    const SimulationOptions options = pointSimulation(base, setting);
    const StepperChoice choice = planRun(plant, controller, plant.restingState(base.q_initial), base.q_desired, options);
    // A stiff run on rosenbrock4 costs what its motion needs: only the explicit ones count.
    if (choice.stiff && choice.integrator != Integrator::rosenbrock4 && choice.stiff->explicit_steps > cost.steps)
      cost = {choice.stiff->explicit_steps, choice.stiff->cause()};
    // A sampled run takes at least one step per sample.
    const double samples = options.sampling.sampled() ? options.sampling.rate * options.duration : 0.0;
    if (samples > cost.steps && samples / options.duration > kStiffStepsPerSecond)
      cost = {samples, "a " + number(options.sampling.rate) + "-Hz controller: one step or more per sample"};
  }
  return cost;
}

}  // namespace

void checkRegionCost(const RegionBase& base, const RegionOptions& options) {
  if (!options.simulated) return;
  CornerCost dearest;
  std::string where;
  double sum = 0.0;  // the corners' mean stands for the plane's
  for (double x : {options.x.lo, options.x.hi})
    for (double y : {options.y.lo, options.y.hi}) {
      const CornerCost cost = cornerCost(base, applyAxes(base, options.x, x, options.y, y));
      sum += cost.steps;
      if (cost.steps > dearest.steps) {
        dearest = cost;
        where = options.x.key() + " = " + number(x) + ", " + options.y.key() + " = " + number(y);
      }
    }
  // The first round and its refinement: the seed's planes took 233–332 points for 81 first ones.
  const double first = static_cast<double>(coarseLattice(options.resolution, options.coarse).size());
  const double points = std::min(kRefinementFactor * first, double(options.resolution) * options.resolution);
  const double total = sum / 4.0 * points;
  if (total <= static_cast<double>(options.max_steps)) return;
  throw InputError("--max-steps", 0, "--max-steps",
                   "the region's " + std::to_string(std::lround(points)) + " points (its first " + std::to_string(std::lround(first)) +
                       " and their refinement) would need about " + number(total) +
                       " integration steps, past the budget of " + number(static_cast<double>(options.max_steps)) +
                       ": its runs are stiff (at " + where + ", " + number(dearest.steps) + " steps a run; " +
                       dearest.cause + "). Lower the stiffness or its axis, shorten --duration, or raise --max-steps");
}

}  // namespace ejtune
