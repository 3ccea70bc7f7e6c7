// The sampled inner loop (SPEC §4 "The sampled inner loop"). Within an iteration θ_d and u are
// held, so near the rest point the closed loop is the motor PD of analysis/linearization.hpp —
// but run by a digital controller: the plant ẋ = A x + B u between samples with u held (zero-
// order hold, exact: [A_d B_d] from the exponential of [[A, B], [0, 0]] Δt), the command
//   u_k = −K_P' θ_k − K_D ŵ_k,   ŵ_k = ŵ_{k−1} + a((θ_k − θ_{k−1})/Δt − ŵ_{k−1})   (a = 1: no filter)
// applied d samples later. With z_k = [x_k, θ_{k−1}, ŵ_{k−1}, u_{k−1}, …, u_{k−d}] one sample is
// z_{k+1} = Φ z_k, and ρ_sampled is the spectral radius of Φ.
//
// What it proves: ρ_sampled < 1 is exactly local exponential stability of the sampled loop about
// that rest point (for the linearisation, hence for small enough deviations); ρ_sampled > 1 is
// exactly local instability (the iteration cannot settle there, whatever the learning does).
// What it does not: it says nothing about large moves (the nonlinear arm far from rest, the
// saturation), nothing about noise or quantization (they are not in Φ), and it is checked at the
// rest points given, not over the whole domain. The simulation covers the rest.
#pragma once

#include <optional>
#include <vector>

#include "analysis/linearization.hpp"
#include "controller/sampling.hpp"

namespace ejtune {

/// The plant over one sample with u held: x_{k+1} = A_d x_k + B_d u_k. It does not depend on the
/// gains, so a search computes it once per rest point and rate.
struct HeldPlant {
  Eigen::MatrixXd Ad, Bd;
  double dt = 0.0;
};
HeldPlant zeroOrderHold(const LinearizedPlant& linear, double dt);

/// Φ of one sample at the given rate and delay (sampling.rate > 0).
Eigen::MatrixXd sampledLoopMatrix(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, const Sampling& sampling);
Eigen::MatrixXd sampledLoopMatrix(const HeldPlant& held, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, const Sampling& sampling);
/// The spectral radius of a one-sample map.
double spectralRadius(const Eigen::MatrixXd& phi);

/// ρ_sampled, the spectral radius of sampledLoopMatrix.
double sampledSpectralRadius(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                             const Eigen::VectorXd& kd, const Sampling& sampling);

struct SampledStability {
  double rate = 0.0;                 ///< the rate it was computed at [Hz]
  int delay = 0;                     ///< the delay it was computed at [samples]
  double rho = 0.0;                  ///< ρ_sampled at the given rate and delay
  bool stable = false;               ///< ρ_sampled < 1
  std::optional<double> min_rate;    ///< lowest stable rate at this delay [Hz] (bisection); none: unstable up to 1 MHz
  bool min_rate_below_range = false; ///< stable down to 1 Hz: min_rate is 1 Hz or lower
  std::optional<int> max_delay;      ///< largest stable delay at this rate [samples]; none: unstable at 0
  bool max_delay_at_cap = false;     ///< stable up to kMaxDelay
  /// 2 % settle time of the slowest sampled mode, ln 50/(−ln ρ · rate) [s] (+∞ if not stable).
  double settleTime() const;
};

/// ρ_sampled with the lowest stable rate and the largest stable delay for these gains.
SampledStability analyseSampledLoop(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                    const Eigen::VectorXd& kd, const Sampling& sampling);

}  // namespace ejtune
