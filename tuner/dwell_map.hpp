// The iteration map of the scheme (SPEC §2) linearized at its fixed point, for a finite dwell:
// the timer period T and the cubic reference ramp S. It is the local, exact counterpart of the
// infinite-dwell map of SPEC §4: as T → ∞ its spectral radius tends to ρ_local, and for finite
// T it also carries the transient that an early update learns from.
//
// Deviations from the fixed point: ξ = x − x* (x* = [q_d, θ*, 0, 0], θ* = q_d + K⁻¹g(q_d)),
// w = u_{i−1} − g(q_d), d = θ_{d,i−1} − θ*. During an iteration (linearized closed loop A of
// linearization.hpp, input matrix B = ∂f/∂u, K_P' = K_P/β):
//   ξ̇ = A ξ + B (K_P' v(t) + w),   v(t) = a + s(t)(d − a),  a = ξ_θ(0),
//   s(t) = 3τ² − 2τ³, τ = t/S (s ≡ 1 for a step, S = 0, and for t ≥ S).
// At its end (t = T): w⁺ = w + K_P'(d − ξ_θ(T)),  d⁺ = ξ_θ(T) − ξ_q(T),  ξ⁺ = ξ(T).
// So z = [ξ, w, d] ↦ M z, a 6N × 6N matrix. The polynomial part of the ramp is integrated
// exactly with Van Loan's augmented matrix exponential (the integrals ∫ e^{A(S−t)} B t^k/k! dt,
// k ≤ 3, from one exponential of size 8N), balanced first (the stiff link modes make ‖A‖ large).
#pragma once

#include <Eigen/Dense>

#include "analysis/linearization.hpp"

namespace ejtune {

/// M for period T > 0 and ramp S ≥ 0 (a ramp longer than T is cut by the update, as simulated).
Eigen::MatrixXd dwellIterationMap(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, double period, double ramp);

/// Spectral radius of M: the asymptotic error ratio per iteration (< 1: converges locally).
double dwellSpectralRadius(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                           const Eigen::VectorXd& kd, double period, double ramp);

}  // namespace ejtune
