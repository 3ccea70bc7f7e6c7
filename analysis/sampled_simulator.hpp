// The simulator's digital mode (SPEC §2 "A digital controller", docs/digital_controller.md): every
// Δt = 1/rate the encoders are read (noise, then quantization), the deployable controller's step()
// computes the torque from those readings, and the torque reaches the motor `delay` samples later,
// held constant until the next sample. Between samples the plant is integrated by the same
// adaptive Odeint stepper as in continuous time, restarting at every sample (the torque jumps
// there), so the plant is exact to the integrator's tolerance and the controller is exactly the
// one a robot runs.
#pragma once

#include "analysis/simulator.hpp"
#include "controller/iterative_controller.hpp"

namespace ejtune {

/// Runs controller sampled as options.sampling says, from x0 towards q_desired. The update
/// trigger, the torque limit (saturation on the command) and the budgets come from options.
SimulationResult simulateSampled(const ElasticJointPlant& plant, IterativeController& controller,
                                 const Eigen::VectorXd& x0, const Eigen::VectorXd& q_desired,
                                 const SimulationOptions& options);

}  // namespace ejtune
