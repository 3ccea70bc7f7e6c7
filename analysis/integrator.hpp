// The adaptive, error-controlled steppers the simulator can integrate with (SPEC §2 "what is
// simulated"; the choice changes how a run is computed, not what it models).
//   rkf78   Runge–Kutta–Fehlberg 7(8), Boost.Odeint's runge_kutta_fehlberg78 behind its
//           controlled stepper, error per component in the max norm: the simulator's integrator
//           since the start, and the default.
//   dop853  Dormand–Prince 8(5,3) (Hairer's DOP853), 12 right-hand sides per step (the last is
//           reused as the next step's first), error in the RMS norm combined from its 5th- and
//           3rd-order estimators. Same order as rkf78, a larger stability interval on the
//           imaginary axis (|hλ| ≤ 5.96 against 2.4 for rkf78) and, at every restart, a step
//           limit that keeps the fastest mode of the linearised closed loop inside it: fewer
//           evaluations where the elastic modes bound the step (bench/integrator_bench.cpp,
//           README "simulate").
//   rosenbrock4  Boost.Odeint's 4th-order Rosenbrock method, linearly implicit: its step is set
//           by accuracy alone, however fast the fastest mode (analysis/rosenbrock_stepper.hpp).
//           What a stiff run goes to (analysis/stiffness.hpp).
// A stepper is made per run; restart() is called where the right-hand side jumps (an update).
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ejtune {

enum class Integrator { rkf78, dop853, rosenbrock4 };

/// "rkf78" / "dop853" / "rosenbrock4".
const char* integratorName(Integrator integrator);
/// "rkf78, dop853 or rosenbrock4": for messages.
inline constexpr const char* kIntegratorNames = "rkf78, dop853 or rosenbrock4";
/// The integrator with that name, if any.
std::optional<Integrator> parseIntegrator(const std::string& name);

using OdeState = std::vector<double>;
/// ẋ = f(x, t), writing dxdt (already sized like x).
using OdeSystem = std::function<void(const OdeState& x, OdeState& dxdt, double t)>;

class AdaptiveStepper {
 public:
  virtual ~AdaptiveStepper() = default;

  /// One attempt of a step dt from (t, x). Accepted: x and t advance, dt becomes the step the
  /// error control suggests next, returns true. Rejected: x and t unchanged, dt becomes the
  /// smaller step to retry with, returns false. A non-finite error estimate is accepted, so that
  /// the caller sees the non-finite state (a blow-up is a result, SPEC §2).
  virtual bool tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) = 0;

  /// (Re)starts at (t, x): at the start of a run and wherever the right-hand side jumps (the
  /// control at an update). Forgets whatever the last step carried over (a derivative reused
  /// first-same-as-last) and may look at the system there (dop853: its step limit).
  virtual void restart(const OdeSystem& system, const OdeState& x, double t) {}
  /// After a jump of a held input (the sampled controller's torque at each sample): the solution
  /// restarts there, but ∂f/∂x — what restart() measures for DOP853's step limit — is unchanged
  /// (the plant is affine in u), so that is kept. Costs nothing; restart() costs 4N + 1 evaluations.
  virtual void resume(const OdeSystem& system, const OdeState& x, double t) { restart(system, x, t); }
};

/// The stepper for integrator with per-component tolerances atol + rtol·|x_i|.
std::unique_ptr<AdaptiveStepper> makeStepper(Integrator integrator, double absolute_tolerance,
                                             double relative_tolerance);

}  // namespace ejtune
