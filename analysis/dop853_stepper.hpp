// DOP853 (Hairer, Nørsett & Wanner, Solving ODEs I, §II.10): the Dormand–Prince explicit
// Runge–Kutta pair of order 8 with 12 stages, first-same-as-last (the 13th evaluation, f at the
// new point, is the next step's first stage and enters the error estimate).
//   x_{n+1} = x_n + h Σ_i b_i k_i,   k_i = f(t_n + c_i h, x_n + h Σ_{j<i} a_ij k_j)
//   err = h ‖e5‖² / √((‖e5‖² + 0.01 ‖e3‖²) · m),  e5 = Σ E5_i k_i / s, e3 = Σ E3_i k_i / s,
//   s_j = atol + rtol · max(|x_{n,j}|, |x_{n+1,j}|)  (‖·‖ Euclidean over the m components)
// A step is accepted when err ≤ 1; the next step is h · clamp(0.9 err^(−1/8), 0.2, 10), never
// larger right after a rejection (as Hairer's code and SciPy do). Allocation-free after the
// first step.
//
// Step limit. Where the arm's elastic modes are much faster than the motion (the light wrist
// links of the iiwa: |λ| ≈ 2400 rad/s), an error-controlled explicit method is stability-bound:
// the controller grows h until the fastest mode leaves the stability region, the mode's
// (numerical) growth makes the error estimate jump, steps are rejected and the mode is left
// excited up to the tolerance (rkf78 at 1e-6 on the iiwa: a quarter of its steps rejected and an
// update error 30 times that of a tight run). At each restart this stepper therefore takes the
// spectral radius ρ of ∂f/∂x (forward differences, one evaluation per state, eigenvalues of the
// m × m matrix) and never steps beyond 0.9 · 5.96 / ρ. The limit only ever shortens a step, so the
// error control still decides accuracy; a state whose ρ grows past the estimate between restarts
// is caught by it as before.
#pragma once

#include <limits>

#include "analysis/integrator.hpp"

namespace ejtune {

class Dop853Stepper final : public AdaptiveStepper {
 public:
  Dop853Stepper(double absolute_tolerance, double relative_tolerance);

  bool tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) override;
  void restart(const OdeSystem& system, const OdeState& x, double t) override;
  void resume(const OdeSystem&, const OdeState&, double) override {
    have_first_stage_ = false;  // the stored first stage was for the old input
    last_rejected_ = false;
  }

  /// The longest step the current restart allows (infinite before the first restart).
  double stableStep() const { return stable_step_; }

  /// |R(iy)| ≤ 1 for |y| ≤ this, R the stability polynomial of the 12-stage order-8 step
  /// (computed from the tableau; tests/integrator_test.cpp checks it on y' = iωy). Along the
  /// other rays of the left half-plane the region reaches further (6.39 on the negative axis).
  static constexpr double kImaginaryStabilityBound = 5.96;
  /// Fraction of that bound used: ρ is taken at the restart state, and M(q) moves during an
  /// iteration (iiwa: ρ = 2378 rad/s at q = 0, 2283 at the target, 4 % apart).
  static constexpr double kStabilitySafety = 0.9;
  /// No Jacobian beyond this many states (its eigenvalues cost O(m³)); no limit then.
  static constexpr int kMaxStabilityStates = 128;

 private:
  double absolute_tolerance_, relative_tolerance_;
  bool have_first_stage_ = false;  // stages_[0] holds f(t, x) of the current point
  bool last_rejected_ = false;
  double stable_step_ = std::numeric_limits<double>::infinity();
  std::vector<OdeState> stages_;   // k_1 … k_12 and f(t + h, x_{n+1})
  OdeState stage_state_, next_state_;
};

}  // namespace ejtune
