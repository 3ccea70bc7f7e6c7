// The stepper for stiff runs: Boost.Odeint's rosenbrock4 (Shampine's 4th-order Rosenbrock method,
// embedded 3rd-order error estimate) behind its rosenbrock4_controller. A Rosenbrock method solves
// one linear system with W = I/(γh) − ∂f/∂x per stage instead of stepping explicitly, so its step
// is set by accuracy, not by the fastest mode: a joint of 1e12 Nm/rad or a K_D of 1e9 that would
// cost an explicit method millions of steps per simulated second costs it what the motion needs.
// ∂f/∂x and ∂f/∂t come from forward differences (analysis/ode_jacobian.hpp), m + 1 evaluations a
// step (the plant's M(q)⁻¹ and the controllers would need their own derivatives otherwise).
// Odeint works on uBLAS vectors; the states are copied in and out, which at 12–40 components is
// small next to the m + 7 evaluations of a step.
#pragma once

#include <memory>

#include "analysis/integrator.hpp"

namespace ejtune {

class Rosenbrock4Stepper final : public AdaptiveStepper {
 public:
  Rosenbrock4Stepper(double absolute_tolerance, double relative_tolerance);
  ~Rosenbrock4Stepper() override;

  bool tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) override;
  /// A jump of the right-hand side: the controller's step-size memory (its error and step of the
  /// last accepted step) belongs to the old one, so the controller starts afresh.
  void restart(const OdeSystem& system, const OdeState& x, double t) override;
  void resume(const OdeSystem& system, const OdeState& x, double t) override { restart(system, x, t); }

 private:
  struct Odeint;  // the uBLAS state and Odeint's controller, kept out of this header
  double absolute_tolerance_, relative_tolerance_;
  std::unique_ptr<Odeint> odeint_;
};

}  // namespace ejtune
