// The sampled inner loop as a constraint of tuning (SPEC §4, §5; issue 22): with a digital
// controller a candidate's loop must be stable as sampled — ρ_sampled below 1 with a margin — at
// every tuning target, on every tuning plant. A candidate that fails is infeasible, scored without
// simulating it: a slowly unstable sampled loop (ρ = 1.0002 at 1 kHz grows by e^0.2 a second)
// can look converged within a horizon and then drift away on the robot.
//
// The margin: the slowest sampled mode must settle to 2 % within kSampledSettleLimit, i.e.
// ρ ≤ exp(−ln 50 / (kSampledSettleLimit · rate)) (1 kHz: ρ ≤ 0.99961). This is a local, exact
// statement at the rest points checked (analysis/sampled_loop.hpp says what it does not prove).
#pragma once

#include <vector>

#include "analysis/sampled_loop.hpp"
#include "tuner/search_space.hpp"

namespace ejtune {

/// [s] the 2 % settle time the slowest sampled mode may take at a rest point.
inline constexpr double kSampledSettleLimit = 10.0;

class SampledGate {
 public:
  /// One held plant per rest point (the tuning targets and the workspace's sampled rest points of
  /// the dwell bound, on the nominal plant); sampling.rate > 0.
  SampledGate(const std::vector<LinearizedPlant>& rest_points, const Sampling& sampling);
  std::size_t restPoints() const { return held_.size(); }

  double largestRadius() const { return rho_max_; }  ///< the margin: ρ allowed
  /// max over the rest points of ρ_sampled(candidate).
  double radius(const Candidate& candidate) const;
  /// How far the candidate is beyond the margin, relative: (ρ − ρ_max)/(1 − ρ_max), 0 when within.
  double excess(const Candidate& candidate) const;
  /// A start for the search within the margin: candidate with K_P' and K_D scaled by s_p, s_d from
  /// a grid (s_p ≤ 1, the largest that is within; then the smallest ρ), clamped to the bounds.
  /// The candidate itself when it is within already, or when no scaling is.
  Candidate stabilise(const Candidate& candidate, const SearchBounds& bounds) const;

 private:
  Sampling sampling_;
  double rho_max_;
  std::vector<HeldPlant> held_;
};

}  // namespace ejtune
