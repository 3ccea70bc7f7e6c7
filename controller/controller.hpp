// A controller turns the measured state into a motor torque u; it never integrates (the
// simulator does) and never computes physics (the plant does). Controllers that learn between
// iterations (the iterative scheme) are told when an iteration ends through update().
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>

namespace ejtune {

class Controller {
 public:
  virtual ~Controller() = default;

  virtual std::string name() const = 0;

  /// Extra continuous states the controller integrates with the plant (e.g. a PID integral).
  virtual int integratorStates() const { return 0; }

  /// Called once at the start of a run with the initial time and plant state.
  virtual void start(double t0, const double* x) = 0;

  /// u(t, x, z), allocation-free; z are the integrator states (may be null when there are none).
  virtual void torque(double t, const double* x, const double* z, double* u) const = 0;

  /// ż for the integrator states.
  virtual void integratorDerivative(double t, const double* x, const double* z, double* dz) const {}

  /// Whether the controller learns at iteration ends (so the update trigger matters).
  virtual bool learns() const { return false; }

  /// End of an iteration at time t with plant state x (only called when learns()).
  virtual void update(double t, const double* x) {}

  /// The learned feed-forward u_i and motor reference θ_{d,i} (empty for non-learning ones).
  virtual Eigen::VectorXd feedForward() const { return {}; }
  virtual Eigen::VectorXd motorReference() const { return {}; }

  /// How much longer than its nominal length the current iteration must last [s] (a
  /// speed-limited ramp stretched beyond S); the trigger waits that much more.
  virtual double iterationStretch() const { return 0.0; }
};

}  // namespace ejtune
