// How stiff a run is, measured before it starts (issue 25), and the stepper that follows from it.
// The fastest mode of the linearised right-hand side at the start state, λ with the largest |λ| of
// ∂f/∂x, sets the longest step an explicit method can take: b/|λ|, b the stepper's stability
// bound. A run of duration D then needs at least D·|λ|/b explicit steps however smooth its motion
// (the seed arm at K = 1e9: 347 000 estimated for 12 s, 358 684 taken by rkf78).
//
// What the run does about it, once the explicit steps per simulated second pass
// kStiffStepsPerSecond:
//   - a fast mode that is damped (|Re λ| ≥ |Im λ|: a K_D of 1e9 on a rotor) goes to rosenbrock4
//     (analysis/rosenbrock_stepper.hpp), whose step accuracy alone sets: the mode decays and
//     needs no resolving (seed arm, K_D = 1e9, 12 s: 806 steps against 5e9);
//   - a fast mode that oscillates (a joint of 1e9 Nm/rad on a light link) stays on the explicit
//     stepper: its oscillation is motion the error control must follow, so an implicit method
//     gains nothing (rosenbrock4 took 3.3 million steps where rkf78 took 0.8 million, on a 1-g
//     link at 1e9 Nm/rad);
//   - a run whose explicit steps would pass its step budget is refused (with the joint and the
//     parameter that make it stiff and the steps it would take) after kRefusalProbeSteps steps:
//     long enough for a run that blows up to show it (absurd gains, K_P/β = 1e15, diverge in
//     one step, and that is their result), short enough to be up front (milliseconds).
#pragma once

#include <complex>
#include <optional>
#include <string>

#include "analysis/integrator.hpp"

namespace ejtune {

class ElasticJointPlant;
struct SimulationOptions;

/// The fastest mode at a state, and what an explicit stepper would pay for it.
struct StiffnessEstimate {
  double spectral_radius = 0.0;      ///< max |λ| of ∂f/∂x [1/s]
  std::complex<double> fastest;      ///< that eigenvalue
  double oscillating_radius = 0.0;   ///< max |λ| over the eigenvalues with |Im λ| > |Re λ|
  int fastest_state = -1;            ///< the state component its eigenvector is largest in
  int dof = 0;                       ///< joints: states [q, θ, q̇, θ̇], then the controller's own
  double joint_stiffness = 0.0;      ///< K of the joint the fastest mode lives on [Nm/rad]
  double joint_rotor_inertia = 0.0;  ///< its B [kg m²]
  double explicit_rate = 0.0;        ///< the explicit stepper's least steps a second: max |λ|/b
  double oscillating_rate = 0.0;     ///< the same over the oscillating modes alone
  double explicit_steps = 0.0;       ///< the explicit stepper's least steps for the horizon

  bool damped() const { return std::abs(fastest.real()) >= std::abs(fastest.imag()); }
  /// What makes it stiff, in the arm's words: the joint, the side, the kind of mode and the
  /// parameters that set it ("joint 3's motor: a damped mode at 1e+09 /s, set by ...").
  std::string cause() const;
};

/// The Runge–Kutta–Fehlberg 7(8) step's stability interval: |R(iy)| ≤ 1 for |y| ≤ 2.37 on the
/// imaginary axis, where the elastic modes sit, and |R(−y)| ≤ 1 for y ≤ 5.0 on the negative real
/// axis, where the damped ones do (tests/stiff_integrator_test.cpp measures both). DOP853 keeps
/// its own step limit, 0.9 × 5.96/ρ (analysis/dop853_stepper.hpp), along every direction.
inline constexpr double kRkf78ImaginaryBound = 2.37;
inline constexpr double kRkf78RealBound = 5.0;
/// Explicit steps per simulated second past which a run counts as stiff. The arms ejtune ships
/// need 120 (seed) to 1 000 (iiwa, its wrist modes at 2 400 rad/s) a second; 1e4 is the seed arm at
/// K ≈ 1e7 Nm/rad, where the stiffness, not the motion, has begun to set the step.
inline constexpr double kStiffStepsPerSecond = 1e4;
/// Attempted steps a run to be refused takes first (see the file comment).
inline constexpr long kRefusalProbeSteps = 1000;

/// The estimate at (t, x) for a horizon of duration [s] with the explicit stepper `integrator`:
/// m + 1 evaluations and the m × m eigenproblem. A non-finite Jacobian gives spectral_radius 0
/// (the run then shows the blow-up).
StiffnessEstimate estimateStiffness(const OdeSystem& system, const OdeState& x, double t, double duration,
                                    Integrator integrator, const ElasticJointPlant& plant);

/// b: the explicit stepper's longest stable step is b/|λ| for a mode λ, damped or oscillating.
double stabilityBound(Integrator integrator, bool damped);

/// What a run integrates with.
struct StepperChoice {
  Integrator integrator = Integrator::rkf78;
  std::optional<StiffnessEstimate> stiff;  ///< set when the estimate passed kStiffStepsPerSecond
  std::string refusal;                     ///< not "" when the run cannot finish within its budget: why
};

/// options.integrator, or rosenbrock4 for a damped stiff run when options.choose_stiff_integrator,
/// or a refusal when the explicit steps would pass options.max_steps.
StepperChoice chooseStepper(const OdeSystem& system, const OdeState& x, double t, const SimulationOptions& options,
                            const ElasticJointPlant& plant);

}  // namespace ejtune
