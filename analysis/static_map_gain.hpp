// How strongly the infinite-dwell map (analysis/static_map.hpp) can contract anywhere, not only
// at q_d: a global counterpart of ρ_local, much less conservative than conditions (a)–(d).
//
// The map is u_{i−1} ↦ u_i = g(q) with q solving g(q) + K_s (q − q_d) = u_{i−1} (header of
// static_map.hpp, with θ_{d,i−1} = q_d + K⁻¹u_{i−1}). Wherever G(q) + K_s ≻ 0 its Jacobian is
// J(q) = G(q) (G(q) + K_s)⁻¹; in the weighted norm ‖v‖ = ‖K_s^{-1/2} v‖₂ it is the symmetric
// G̃ (I + G̃)⁻¹, G̃ = K_s^{-1/2} G(q) K_s^{-1/2}, so its norm there is its spectral radius
//   gain(q) = max_j |μ_j/(1 + μ_j)|,   μ_j the eigenvalues of G̃(q).
// By the mean-value theorem, L = sup_q gain(q) < 1 (with G + K_s ≻ 0 everywhere) makes the map a
// global contraction with factor L in that norm.
//
// Two numbers come out:
//   estimate     — sup of gain(q) over the domain by low-discrepancy sampling and NLopt local
//                  refinement (like α): a lower bound on L. ESTIMATED, not proven.
//   series_bound — |μ| ≤ a = α/λ_min(K_s) gives gain ≤ a/(1 − a) for a < 1, which is < 1 iff
//                  λ_min(K_s) > 2α. PROVEN (given α ≥ sup‖∂g/∂q‖₂), still far below (a)–(d).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include <Eigen/Dense>

#include "controller/iterative_controller.hpp"
#include "model/arm.hpp"

namespace ejtune {

struct GlobalGainOptions {
  long samples = 20000;        ///< scrambled Halton samples over the domain
  std::uint64_t seed = 1;      ///< scrambling seed: reproducible
  int local_starts = 8;        ///< NLopt (Sbplx) refinements from the best samples
  int local_evaluations = 400; ///< per refinement
};

struct GlobalGainResult {
  double estimate = 0.0;         ///< max gain(q) found (+∞ where G + K_s is not positive definite)
  Eigen::VectorXd argmax;        ///< where it was found
  bool defined_everywhere = true;///< no evaluated q had G(q) + K_s indefinite
  long evaluations = 0;
  double seconds = 0.0;
  double alpha = 0.0;            ///< the α of the series bound
  double series_stiffness_min = 0.0;  ///< λ_min(K_s)
  double series_ratio = 0.0;     ///< a = α/λ_min(K_s)
  double series_bound = 0.0;     ///< a/(1 − a) for a < 1, else +∞ (proven)

  bool contractsEstimated() const { return estimate < 1.0; }
  bool contractsProven() const { return series_bound < 1.0; }

  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// gain(q) for the series stiffness K_s; +∞ when G(q) + K_s is not positive definite.
double mapLocalGain(const RigidBodyModel& model, const Eigen::VectorXd& series_stiffness,
                    const Eigen::VectorXd& q);

/// The estimate over the arm's domain (joint limits, else the torus [−π, π]ᴺ) and the series bound
/// with `alpha` (an upper bound on ‖∂g/∂q‖₂).
GlobalGainResult estimateGlobalGain(const Arm& arm, const IterativeGains& gains, double alpha,
                                    const GlobalGainOptions& options = {});

}  // namespace ejtune
