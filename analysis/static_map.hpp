// The infinite-dwell iteration map (SPEC §4): what the iterative scheme does when every
// iteration waits for its true equilibrium, computed with Newton solves, no time integration.
//
// Iteration i holds θ_ref = θ_{d,i−1} and u_{i−1} fixed and comes to rest where
//   link:  g(q) + K (q − θ) = 0                          ⇒ θ = q + K⁻¹ g(q)
//   motor: K (θ − q) = K_P' (θ_ref − θ) + u_{i−1},       K_P' = K_P/β,
// i.e. g(q) + K_P'(q + K⁻¹g(q) − θ_{d,i−1}) = u_{i−1}. Eliminating θ, these rest points are the
// stationary points of the potential (the joint spring K in series with the PD "spring" K_P',
// whose rest position the feed-forward shifts to r)
//   W(q) = U(q) + ½ (q − r)ᵀ K_s (q − r),   K_s = K K_P' (K + K_P')⁻¹,   r = θ_ref + K_P'⁻¹ u_{i−1},
// since ∇W = g(q) + K_s (q − r) = (I + K_P'K⁻¹)⁻¹ [g(q) + K_P'(q + K⁻¹g(q) − θ_ref) − u_{i−1}].
// The update law (SPEC §2, controller/iterative_controller.hpp) then gives
//   u_i = K_P'(θ_{d,i−1} − θ_i) + u_{i−1} = g(q_i),   θ_{d,i} = θ_i + q_d − q_i = q_d + K⁻¹ u_i.
//
// Per iteration we report what is proven and what is not:
//   stable  — ∇²W = G(q) + K_s positive definite at the solution: a strict local minimum of the
//             potential, which (with K_D > 0) is the Lyapunov function of the iteration. Proven.
//   unique  — λ_min(K_s) > α makes W strictly convex on ℝᴺ: exactly one rest point. Proven (given
//             α ≥ sup‖∂g/∂q‖). Otherwise a few extra Newton starts look for another stable rest
//             point: "none found" is an estimate, not a proof.
//
// Near the fixed point (q = q_d, u = g(q_d)) the map u_{i−1} ↦ u_i has the Jacobian
//   J = G (G + K_P'(I + K⁻¹G))⁻¹ (I + K_P'K⁻¹) = G (G + K_s)⁻¹,   G = ∂g/∂q(q_d),
// similar to the symmetric G̃(I + G̃)⁻¹ with G̃ = K_s^{-1/2} G K_s^{-1/2}: its eigenvalues are
// μ/(1 + μ) for the eigenvalues μ of G̃, and ρ_local = max |μ/(1 + μ)| is the exact asymptotic
// error ratio per iteration (a local rate, not a global guarantee).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/iterative_controller.hpp"
#include "model/arm.hpp"

namespace ejtune {

struct EquilibriumOptions {
  int max_newton_steps = 100;
  double step_tolerance = 1e-12;  ///< converged when the Newton step ‖Δq‖∞ falls below this [rad]
  double max_step = 1.0;          ///< longest Newton step ‖Δq‖∞ [rad]: stay in the start's basin
  /// When uniqueness is not proven: extra Newton starts, uniform in the box that holds every rest
  /// point (|q_j − r_j| ≤ απ/k_s,j, clamped to [π, 4π]; ±2π when α is unknown), that look for
  /// another stable rest point. 0 disables the search.
  int uniqueness_starts = 8;
  std::uint64_t seed = 1;         ///< for the extra starts (reproducible)
};

/// Where one iteration comes to rest.
struct IterationEquilibrium {
  Eigen::VectorXd q, theta;            ///< rest point, θ = q + K⁻¹ g(q)
  bool converged = false;              ///< Newton met step_tolerance at a positive definite ∇²W
  int newton_steps = 0;
  double residual = 0.0;               ///< ‖g + K_P'(q + K⁻¹g − θ_ref) − u_prev‖∞ [Nm]
  double hessian_min_eigenvalue = 0.0; ///< λ_min(G(q) + K_s) [Nm/rad]
  bool stable = false;                 ///< hessian_min_eigenvalue > 0 (proven)
  bool unique_proven = false;          ///< λ_min(K_s) > α (proven)
  bool other_found = false;            ///< the multi-start search found another stable rest point
  Eigen::VectorXd other_q;             ///< that rest point, when found
};

/// K_s = K K_P'(K + K_P')⁻¹, per joint k_i (k_P,i/β)/(k_i + k_P,i/β): K in series with K_P/β.
Eigen::VectorXd seriesStiffness(const Eigen::VectorXd& stiffness, const IterativeGains& gains);

/// Solves the rest point of one iteration with motor reference θ_ref and feed-forward u_prev,
/// starting Newton at q_guess. `alpha` (an upper bound on ‖∂g/∂q‖₂, or NaN when unknown) decides
/// whether uniqueness is proven.
IterationEquilibrium solveIterationEquilibrium(const Arm& arm, const IterativeGains& gains,
                                               const Eigen::VectorXd& theta_ref,
                                               const Eigen::VectorXd& u_prev,
                                               const Eigen::VectorXd& q_guess, double alpha,
                                               const EquilibriumOptions& options = {});

/// One iteration of the static sequence: its rest point and what the update law learned there.
struct StaticIteration {
  int index = 0;                 ///< i = 1, 2, ...
  Eigen::VectorXd q, theta;      ///< q_i, θ_i
  Eigen::VectorXd u, theta_d;    ///< u_i, θ_{d,i}
  double error = 0.0;            ///< ‖q_d − q_i‖₂ (as `simulate` reports it)
  IterationEquilibrium equilibrium;
};

/// The longest static sequence asked for: each iteration is kept (and listed by `check`), and a
/// sequence that has not met its tolerance by then is at its rounding floor or not contracting
/// (ρ_local = 0.999 meets 1e-3 from 1 rad in ~7000 iterations).
inline constexpr int kMaxStaticIterations = 10000;

struct StaticMapOptions {
  double tolerance = 1e-3;       ///< stop once ‖q_d − q_i‖∞ ≤ tolerance [rad] (SPEC §2's default)
  int max_iterations = 100;      ///< at most kMaxStaticIterations
  double divergence_error = 1e3; ///< stop as diverged once ‖q_d − q_i‖∞ exceeds this [rad]
  /// Stop once an iteration repeats the one before to rounding at an error at the rounding floor
  /// (every further one would repeat it too); false runs every iteration up to the limit.
  bool stop_at_fixed_point = true;
  EquilibriumOptions equilibrium;
};

struct StaticSequence {
  Eigen::VectorXd q0, q_desired;
  std::vector<StaticIteration> iterations;
  double tolerance = 0.0;
  bool converged = false;                ///< ‖q_d − q_i‖∞ ≤ tolerance reached
  std::optional<int> iterations_to_tolerance;
  bool diverged = false;
  std::string stop_reason;                ///< "tolerance reached", "at its fixed point ...", ...
  bool all_stable = false;               ///< every rest point a strict local minimum (proven)
  bool all_unique_proven = false;        ///< every rest point proven unique
  bool other_equilibrium_found = false;  ///< some iteration had another stable rest point
  // The fixed point q_d, u = g(q_d):
  double rho_local = 0.0;                ///< spectral radius of J
  Eigen::VectorXd jacobian_eigenvalues;  ///< μ/(1 + μ), ascending in μ
  bool fixed_point_stable = false;       ///< G(q_d) + K_s positive definite
  std::optional<double> observed_ratio;  ///< error_i/error_{i−1} at the last iteration

  /// SPEC §8 "static": {"rho_local", "iterations": [{"q", "u", "theta_d", "error", ...}], + extras}.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// The static sequence from q_0 (the Newton start of the first iteration; later iterations start
/// from the previous rest point, as the motion does), u_0 = 0, θ_{d,0} = q_d.
StaticSequence iterateStaticMap(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& q_desired, double alpha,
                                const StaticMapOptions& options = {});

/// ρ_local: spectral radius of J = G (G + K_s)⁻¹ at q_d. +∞ when G + K_s is singular. Fast and
/// allocation-free (bounded-size Eigen storage), for tuners that call it many times.
double rhoLocal(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q_desired);

/// The eigenvalues μ/(1 + μ) of J at q (ascending in μ) and λ_min(G(q) + K_s).
struct MapSpectrum {
  Eigen::VectorXd eigenvalues;
  double spectral_radius = 0.0;         ///< +∞ when some μ = −1
  double hessian_min_eigenvalue = 0.0;  ///< λ_min(G(q) + K_s)
};
MapSpectrum mapSpectrum(const RigidBodyModel& model, const Eigen::VectorXd& series_stiffness,
                        const Eigen::VectorXd& q);

/// J = G (G + K_s)⁻¹ at q_d (a plain matrix, for reports and tests).
Eigen::MatrixXd mapJacobian(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q_desired);

}  // namespace ejtune
