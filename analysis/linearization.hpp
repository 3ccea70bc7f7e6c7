// The closed loop linearized at its fixed point (SPEC §5 surrogate). At convergence the scheme
// holds θ_d = θ* = q_d + K⁻¹g(q_d) and u_ff = g(q_d), so near q_d it acts as the motor PD
//   u = (K_P/β)(θ* − θ) − K_D θ̇ + g(q_d),
// and the deviation δx = x − x*, x* = [q_d, θ*, 0, 0], obeys δẋ = A δx with
//   A = ∂f/∂x + ∂f/∂u · ∂u/∂x,   ∂u/∂x = [0, −K_P/β, 0, −K_D].
// ∂f/∂x and ∂f/∂u come from central differences of ElasticJointPlant::derivatives (the plant's
// physics exactly, reduced or complete model, any dissipation); they do not depend on the gains,
// so one LinearizedPlant serves every candidate of an optimization.
#pragma once

#include <complex>

#include <Eigen/Dense>

#include "model/elastic_plant.hpp"

namespace ejtune {

struct LinearizedPlant {
  Eigen::VectorXd q_desired;
  Eigen::MatrixXd state_jacobian;  ///< ∂f/∂x at (x*, u* = g(q_d)), 4N × 4N
  Eigen::MatrixXd input_jacobian;  ///< ∂f/∂u, 4N × N
};

/// Linearizes the plant at rest at q_d with θ* = q_d + K⁻¹g(q_d), u* = g(q_d).
LinearizedPlant linearizePlant(const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired);

/// A for the motor PD with K_P' = K_P/β (diagonal) and K_D (diagonal).
Eigen::MatrixXd closedLoopMatrix(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                 const Eigen::VectorXd& kd);

struct ClosedLoopModes {
  std::complex<double> slowest;  ///< the eigenvalue with the largest real part
  double decay_rate = 0.0;       ///< σ = −Re(slowest); ≤ 0 means the linear loop is not stable
  /// Time for the slowest mode to shrink by `factor`: ln(1/factor)/σ (+∞ if σ ≤ 0).
  double settlingTime(double factor) const;
};

ClosedLoopModes closedLoopModes(const Eigen::MatrixXd& A);

/// The plant's fastest natural rate max |λ(∂f/∂x)| [rad/s] (motor open, u held at g(q_d)): for
/// an elastic joint about √(k_i/m_ii), a light wrist link on a stiff drive making it large. An
/// explicit integrator's step is tied to it, so the step budget of a sensible run scales with it.
double fastestRate(const LinearizedPlant& linear);

}  // namespace ejtune
