// What `check` says of the sampled inner loop (SPEC §4, §8 "sampled"): ρ_sampled, the lowest
// stable rate and the largest stable delay, at each rest point it checks, and the worst of them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/sampled_loop.hpp"
#include "controller/iterative_controller.hpp"
#include "model/arm.hpp"

namespace ejtune {

struct SampledCheck {
  Sampling sampling;
  std::vector<Eigen::VectorXd> points;     ///< the rest points checked
  std::vector<SampledStability> at_point;  ///< one per point
  SampledStability worst;  ///< largest ρ, highest min_rate, smallest max_delay over the points
  /// The arm's springs and links have no damping: an elastic mode is damped only through the
  /// motor, and the sample-and-hold lag can undo that (iiwa7 at 1 kHz: ρ 1.0001 undamped, 0.995
  /// with 0.1 Nm s/rad on each spring). Reported, because it is a modelling choice.
  bool undamped = false;

  nlohmann::json toJson() const;  ///< {"rho", "stable", "min_rate", "max_delay", "rate", "delay", "points": [..]}
  std::string briefReport() const;
};

/// The sampled loop of gains on arm (reduced model) at each rest point; arm.sampling must be sampled.
SampledCheck checkSampledLoop(const Arm& arm, const IterativeGains& gains, const std::vector<Eigen::VectorXd>& points);

}  // namespace ejtune
