#include "reports/run_convergence.hpp"

#include <algorithm>

namespace ejtune {

void RunConvergence::record(const SimulationResult& run) {
  converged = run.converged;
  diverged = run.diverged;
  convergence_time = run.convergence_time;
  updates = run.updateCount();
  iterations = updates;
  // t_c is never later than a fast-forward's start (the band held there): the simulated updates have it.
  if (run.convergence_time)
    iterations = std::count_if(run.updates.begin(), run.updates.end(),
                               [&](const UpdateRecord& u) { return u.time <= *run.convergence_time; });
  final_error = run.final_error;
}

nlohmann::json RunConvergence::toJson() const {
  return {{"converged", converged},
          {"diverged", diverged},
          {"convergence_time", convergence_time ? nlohmann::json(*convergence_time) : nlohmann::json()},
          {"iterations", iterations},
          {"updates", updates},
          {"final_error", final_error}};
}

}  // namespace ejtune
