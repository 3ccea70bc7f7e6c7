// The fast-forward of a learning run that sits at its fixed point (issue 25, README "simulate").
// The scheme's fixed point (SPEC §2) is q = q_d, θ = θ* = q_d + K⁻¹g(q_d), u = u* = K(θ* − q_d),
// at rest. Once a run is there and an update changes θ_d and u by nothing beyond the run's
// resolution, every later iteration repeats the last one: the rest of the horizon is known and
// is not integrated (SimulationResult::fast_forward).
//
// The resolution r(x) of a state value x is what the run carries of it: the integrator's per-step
// tolerance atol + rtol·|x| (a change below it is the integrator's noise: at rest on the seed arm
// with the default 1e-9 the positions wander by ~1e-11 rad and the speeds by up to ~1e-9 rad/s,
// however long the run), or kRoundingUlps ulps of max(1, |x|) where that is coarser (rounding:
// the sampled loop's velocity estimate multiplies the rounding of θ by K_D·rate/K'; measured up to
// 30 ulps at 1 kHz). With τ_j = (K_j + K'_j)·r(θ_j) + kRoundingUlps·ε·|u_j|, the torque that
// resolution makes through the spring and the law (K' = K_P/β), an update is at the fixed point
// when for every joint j
//   at rest             |q̇_j| ≤ r(q̇_j),  |θ̇_j| ≤ r(θ̇_j)
//   at the fixed point   |q_j − q_d,j| ≤ r(q_j),  |θ_j − θ*_j| ≤ r(θ_j),  |u_j − u*_j| ≤ τ_j
//   nothing learned      |Δθ_d,j| ≤ r(θ_j),  |Δu_j| ≤ τ_j
// (the state is then a rest point of the closed loop, to its resolution). Two such updates in a
// row, the iteration between them as long as the one before, and ended by the clock (a timer, or
// the sampled loop's sample grid; not a velocity test at a step end, which the integrator's error
// control places differently in each iteration), give the iteration length of the rest.
#pragma once

#include <optional>

#include <Eigen/Dense>

#include "analysis/simulator.hpp"
#include "controller/iterative_controller.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {

/// Rounding, in units in the last place of max(1, |x|), that a value at rest may carry.
inline constexpr double kRoundingUlps = 64.0;

class FixedPointWatch {
 public:
  FixedPointWatch(const ElasticJointPlant& plant, const IterativeGains& gains, const Eigen::VectorXd& q_desired,
                  const SimulationOptions& options);

  /// At the update at time t: x is the plant state (4N) there, u and theta_d what the update
  /// learned; loop_ready says the loop's own conditions hold (the iteration was ended by the
  /// clock, see above, and a sampled controller is at rest: controllerAtRest). Returns the rest of
  /// the horizon when the run sits at its fixed point, else nothing.
  std::optional<FastForward> update(double t, const double* x, const Eigen::VectorXd& u,
                                    const Eigen::VectorXd& theta_d, bool loop_ready);

  /// The sampled loop's own state at rest: its velocity estimate within resolution of zero, and
  /// the torque still in the delay line (applied) within τ of the one just commanded.
  bool controllerAtRest(const Eigen::VectorXd& velocity_estimate, const Eigen::VectorXd& applied,
                        const Eigen::VectorXd& commanded, const Eigen::VectorXd& u) const;

 private:
  double resolution(double value) const;
  double torqueResolution(int j, double theta, double u) const;
  bool atFixedPoint(const double* x, const Eigen::VectorXd& u, const Eigen::VectorXd& theta_d) const;
  FastForward rest(double t, double period, const double* x) const;

  int n_;
  Eigen::VectorXd q_desired_, theta_star_, u_star_, stiffness_, law_gain_;
  double atol_, rtol_, duration_;
  Eigen::VectorXd last_u_, last_theta_d_;  // what the previous update learned (u_0 = 0, θ_{d,0} = q_d)
  double last_time_ = 0.0, last_period_ = -1.0;
  bool last_at_fixed_point_ = false;
};

/// The watch for this run, or nothing where the fast-forward does not apply: turned off, a
/// controller that is not the iterative scheme, or position noise in the sampled loop (every
/// sample reads a new draw, so no update repeats the last and the rest is a random process,
/// not a constant; such a run is simulated to its end or its budget).
std::optional<FixedPointWatch> fixedPointWatch(const ElasticJointPlant& plant, const Controller& controller,
                                               const Eigen::VectorXd& q_desired, const SimulationOptions& options);

}  // namespace ejtune
