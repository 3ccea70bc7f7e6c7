// Stage 1 of tuning (SPEC §5): Ipopt on the smooth surrogate (surrogate.hpp), from a few starts.
// Variables x = [ln K_P (N), ln K_D (N), ln β, γ, ln T, S]; the objective is
//   ln t_pred(K_P/β, K_D, T, S) + w ρ_formula(γ, β)   (strict; the small second term picks,
//   among splits of the same K_P/β, the one with the best a-priori bound),
// and in strict mode (a)–(d) are inequality constraints on their margins (analysis/conditions).
// In relaxed mode β and γ are fixed (β = 1: x holds K_P' = K_P/β directly). The settle model
// fixes T (it sets the period itself). The gradient is a forward difference and the constraint
// Jacobian a central one of these smooth functions; the Hessian is Ipopt's limited-memory
// approximation. The budget is the iteration limit (reproducible); CPU time only guards it.
#pragma once

#include <nlohmann/json.hpp>
#include <atomic>
#include <string>
#include <vector>

#include "model/progress_line.hpp"
#include "tuner/search_space.hpp"
#include "tuner/surrogate.hpp"

namespace ejtune {

struct Stage1Options {
  bool strict = true;
  double alpha = 0.0;               ///< α (upper value of the bracket), strict constraints
  Eigen::VectorXd stiffness;        ///< K, condition (a)
  Eigen::VectorXd rotor_inertia;    ///< B, for the damping scale of the start grid
  SearchBounds bounds;              ///< resolved
  bool with_ramp = true;            ///< S is a variable (else fixed at bounds.ramp.lower)
  int starts = 3;                   ///< Ipopt runs, from the best points of a coarse grid
  int max_iterations = 50;          ///< per Ipopt run
  double max_seconds = 3.0;         ///< all runs together (CPU); a guard at 3× this stops a run
  bool progress = false;            ///< a line per Ipopt run to on_progress
  ProgressLine on_progress;         ///< with progress: "tune: stage 1 run 2: ...", from the calling thread
  const std::atomic<bool>* cancel = nullptr;  ///< set (Ctrl-C): the run stops after its iteration, no new run starts
};

struct Stage1Result {
  bool found = false;                ///< some run ended at a point satisfying the constraints
  Candidate candidate;               ///< the best end point (trigger kind timer, its T and S)
  double beta = 1.0, gamma = 0.0;    ///< the split Ipopt chose (strict)
  double predicted_time = 0.0;       ///< surrogate at the best point [s]
  int runs = 0;
  long evaluations = 0;              ///< surrogate evaluations, all runs
  std::vector<std::string> statuses; ///< Ipopt's status per run
  double seconds = 0.0;
  nlohmann::json toJson() const;
};

Stage1Result runStage1(const Surrogate& surrogate, const Stage1Options& options);

}  // namespace ejtune
