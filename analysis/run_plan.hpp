// What a run would integrate with, without running it: the stiffness estimate at its start and
// the stepper it leads to (analysis/stiffness.hpp). For callers that run many simulations (a
// region report) and want to know their cost before the first one.
#pragma once

#include <Eigen/Core>

#include "analysis/simulator.hpp"
#include "analysis/stiffness.hpp"

namespace ejtune {

/// The choice simulate() would make for this run. The controller is started (as simulate()
/// starts it): pass one made for the purpose.
StepperChoice planRun(const ElasticJointPlant& plant, Controller& controller, const Eigen::VectorXd& x0,
                      const Eigen::VectorXd& q_desired, const SimulationOptions& options);

}  // namespace ejtune
