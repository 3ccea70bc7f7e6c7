// α by sampling (SPEC §3 "sampling"): f at reproducible points of the domain, a lower bound.
#pragma once

#include <cstdint>
#include <vector>

#include "analysis/alpha.hpp"
#include "analysis/alpha_objective.hpp"

namespace ejtune {

struct AlphaPoint {
  double value = 0.0;
  Eigen::VectorXd q;
};

struct SamplingOutcome {
  AlphaPoint best;                  ///< the largest f seen: a lower bound on α
  std::vector<AlphaPoint> leaders;  ///< the best few, best first (starting points for polishing)
  long samples = 0;
  double seconds = 0.0;
};

/// f at `samples` points: Sobol points shifted modulo 1 by a seed-drawn vector (Cranley–Patterson
/// rotation, keeps the low discrepancy and makes the seed matter), or uniform points from
/// std::mt19937_64 (whose output the C++ standard fixes) mapped by the top 53 bits, so the same
/// seed gives the same points everywhere. Keeps the `keep` best. Stops early (fewer samples,
/// reported in `samples`) at max_seconds or once `cancel` is set; progress lines to `progress`
/// (when set) from 1 s on.
SamplingOutcome sampleAlpha(const AlphaObjective& objective, const AlphaDomain& domain, long samples,
                            std::uint64_t seed, AlphaOptions::Sampler sampler, int keep,
                            double max_seconds = 1e300, const ProgressLine& progress = {},
                            const std::atomic<bool>* cancel = nullptr);

}  // namespace ejtune
