// What the region's simulated verdict and reproduce's measures both take from a closed-loop run:
// whether and when it converged (SPEC §2), the iterations it took, and where it ended.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>

#include "analysis/simulation_result.hpp"

namespace ejtune {

struct RunConvergence {
  bool converged = false, diverged = false;
  std::optional<double> convergence_time;  ///< t_c [s]
  long iterations = 0;      ///< updates up to t_c (the iterations it took); all of them when not converged
  long updates = 0;         ///< updates in the whole horizon, fast-forwarded ones included
  double final_error = 0.0; ///< ‖q_d − q‖₂ at the end

  /// Takes these from the run.
  void record(const SimulationResult& run);
  /// converged, diverged, convergence_time (null when not converged), iterations, updates, final_error.
  nlohmann::json toJson() const;
};

}  // namespace ejtune
