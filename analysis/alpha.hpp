// α = sup over the joint domain of ‖∂g/∂q‖₂ (SPEC §3), as a certified bracket [lower, upper].
// The domain is the torus (no limits) or the arm's joint-limit box.
//
// Methods (each in its own file):
//   sampling      alpha_sampling.cpp      uniform or Sobol samples: a lower bound
//   optimization  alpha_optimization.cpp  NLopt DIRECT-L, then L-BFGS and BOBYQA polishes from the
//                                         best samples: a better lower bound and its argmax
//   certified     alpha_certified.cpp     branch and bound on boxes with a proven bound per box,
//                                         from the planar structure (alpha_planar.cpp) or from the
//                                         model's entrywise enclosure of ∂g/∂q
//   all           the three in turn, each starting from what the previous one found.
#pragma once

#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "model/arm.hpp"
#include "model/option_problem.hpp"
#include "model/progress_line.hpp"

namespace ejtune {

struct AlphaOptions {
  enum class Method { sampling, optimization, certified, all };
  /// sampling: low-discrepancy Sobol points (Cranley–Patterson shifted by the seed) or uniform
  /// pseudo-random points (std::mt19937_64, the seed report's method).
  enum class Sampler { sobol, uniform };
  /// certified: the per-box bound. `automatic` takes the planar structure for planar arms and
  /// the model's enclosure otherwise; the other two force one (tests compare them).
  enum class BoxBound { automatic, planar_structure, enclosure };

  Method method = Method::all;
  long samples = 20000;       ///< sampling: number of configurations
  std::uint64_t seed = 1;     ///< sampling and multi-start: reproducible
  Sampler sampler = Sampler::sobol;
  double relative_gap = 1e-9; ///< certified: stop when upper − lower ≤ relative_gap · lower
  long max_boxes = 2'000'000; ///< certified: branch-and-bound budget
  double max_seconds = 8.0;   ///< overall time budget: the bracket found by then is reported, with stop_reason saying so
  /// Progress lines (from 1 s into a run, then every second) to on_progress; none without it.
  bool progress = false;
  /// With progress: receives each line ("alpha: certified: 3 s, ..."), from the calling thread.
  ProgressLine on_progress;
  BoxBound box_bound = BoxBound::automatic;
  int polish_starts = 8;      ///< optimization: local polishes from the best samples
  /// An arm with an uncertain payload or link masses: α is the sup over q and those parameters
  /// (alpha_uncertain.hpp). false: the nominal arm only.
  bool over_uncertainty = true;
  /// Set to stop early (Ctrl-C): sampling and the branch and bound end at their next check with
  /// the bracket reached (stop_reason "interrupted"), the optimization is skipped.
  const std::atomic<bool>* cancel = nullptr;

  /// The first option out of its domain (alpha_options.cpp), named with its flag.
  std::optional<OptionProblem> problem() const;
  /// Where the progress lines go: on_progress when progress is set, else nowhere.
  ProgressLine progressSink() const { return progress ? on_progress : ProgressLine{}; }
  /// Throws InputError("AlphaOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "AlphaOptions"); }
};

struct AlphaResult {
  double lower = 0.0;          ///< a configuration attains it: a lower bound on α
  double upper = 0.0;          ///< provably ≥ ‖∂g/∂q‖₂ everywhere on the domain (+inf if not certified)
  Eigen::VectorXd argmax;      ///< where `lower` is attained
  std::string method;          ///< what was run
  long evaluations = 0;        ///< Hessian evaluations (and boxes, for the certified bound)
  double seconds = 0.0;
  bool certified = false;      ///< upper is a proven bound
  std::string stop_reason;     ///< why the certified search stopped ("gap reached", "budget")
  std::string domain;          ///< "torus" or "limits"
  nlohmann::json details;      ///< per-method numbers
  /// Over an uncertain arm: the plant where `lower` is attained (the parameters that bind).
  std::optional<PlantParameters> worst_case;

  double best() const { return lower; }
  /// upper − lower (+inf when not certified).
  double width() const { return upper - lower; }
  /// SPEC §8: {"lower", "upper", "argmax", "method", "evaluations", "seconds", ...}; an
  /// uncertified upper (+inf) is written as null.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Computes α for the arm on its domain. Thread-safe; reads the arm only.
AlphaResult computeAlpha(const Arm& arm, const AlphaOptions& options);

/// ‖∂g/∂q(q)‖₂, the largest |eigenvalue| of the symmetric Hessian of U.
double gravityJacobianNorm(const RigidBodyModel& model, const Eigen::VectorXd& q);

const char* toString(AlphaOptions::Method method);

}  // namespace ejtune
