#include "tuner/sampled_gate.hpp"

#include <algorithm>
#include <cmath>

namespace ejtune {

SampledGate::SampledGate(const std::vector<LinearizedPlant>& rest_points, const Sampling& sampling)
    : sampling_(sampling), rho_max_(std::exp(-std::log(50.0) / (kSampledSettleLimit * sampling.rate))) {
  for (const LinearizedPlant& linear : rest_points) held_.push_back(zeroOrderHold(linear, sampling.period()));
}

double SampledGate::radius(const Candidate& c) const {
  double rho = 0.0;
  for (const HeldPlant& h : held_)
    rho = std::max(rho, spectralRadius(sampledLoopMatrix(h, c.kp_over_beta, c.kd, sampling_)));
  return rho;
}

double SampledGate::excess(const Candidate& c) const {
  const double rho = radius(c);
  return rho <= rho_max_ ? 0.0 : (rho - rho_max_) / (1.0 - rho_max_);
}

Candidate SampledGate::stabilise(const Candidate& c, const SearchBounds& bounds) const {
  if (excess(c) == 0.0) return c;
  // Smaller gains are not always more stable: with K_D → 0 the undamped plant is marginal (ρ → 1).
  const double kp_scales[] = {1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.12, 0.08, 0.05, 0.03};
  const double kd_scales[] = {3.0, 2.0, 1.4, 1.0, 0.7, 0.5, 0.35, 0.25, 0.18, 0.12, 0.08, 0.05, 0.03};
  for (double sp : kp_scales) {
    Candidate best = c;
    double best_rho = 2.0;
    for (double sd : kd_scales) {
      Candidate t = c;
      t.kp_over_beta = (c.kp_over_beta * sp).cwiseMax(bounds.kp_lower).cwiseMin(bounds.kp_upper);
      t.kd = (c.kd * sd).cwiseMax(bounds.kd_lower).cwiseMin(bounds.kd_upper);
      const double rho = radius(t);
      if (rho < best_rho) best_rho = rho, best = t;
    }
    if (best_rho <= rho_max_) return best;
  }
  return c;
}

}  // namespace ejtune
