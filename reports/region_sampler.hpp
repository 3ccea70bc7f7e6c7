// Adaptive sampling of a plane on a lattice (SPEC §6). The full grid of R × R points is the
// resolution asked for; instead of evaluating all of it, start on a coarse sub-lattice, build the
// Delaunay triangulation of what has been evaluated, and add the lattice point nearest the middle
// of every Delaunay edge whose two ends disagree (on any verdict) and which is longer than one
// lattice step. Repeat until no such edge is left: then every edge the boundary crosses joins
// lattice neighbours, i.e. the boundary is resolved as finely as the full grid, at the cost of
// the points near the boundary only.
#pragma once

#include <atomic>
#include <compare>
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <vector>

#include "model/progress_line.hpp"

namespace ejtune {

struct LatticeIndex {
  int i = 0, j = 0;  ///< 0 ≤ i, j < R
  auto operator<=>(const LatticeIndex&) const = default;
};

/// One number per verdict at a point; > 0 means "inside" (holds, contracts, converges).
using Margins = std::vector<double>;

struct SamplerOptions {
  int resolution = 40;  ///< R: the full grid is R × R
  int coarse = 9;       ///< C: the first round evaluates a C × C sub-lattice (2 ≤ C ≤ R)
  int threads = 2;      ///< points evaluated in parallel
  /// Split every long edge of a triangle whose vertices disagree, not only the disagreeing edges:
  /// the refinement then also creeps along the boundary into features thinner than the coarse
  /// lattice that touch it (a narrow tongue of the region), for some more points.
  bool split_boundary_triangles = true;
  /// At most this many points in all (0: no bound): a refinement round that would pass it is not
  /// run, and the result says so. The coarse round must fit (C² ≤ max_points).
  std::size_t max_points = 0;
  const std::atomic<bool>* cancel = nullptr;  ///< stop between points (Ctrl-C)
  ProgressLine on_note;  ///< notes (fewer threads than asked for); unset: none
};

struct SamplerProgress {
  int finished = 0;        ///< points evaluated so far in this call (not counting known ones)
  int round = 0;           ///< refinement round (0: the coarse lattice)
  int round_size = 0;      ///< points this round evaluates
  int round_finished = 0;  ///< of them, finished
};

struct SamplerResult {
  std::map<LatticeIndex, Margins> samples;  ///< every point with its margins (known ones included)
  int evaluated = 0;   ///< points evaluated by this call
  int reused = 0;      ///< known points the sampler asked for (resume)
  int rounds = 0;      ///< refinement rounds after the coarse one
  bool interrupted = false;
  bool budget_reached = false;  ///< a round was left out: it would have passed max_points
};

/// Evaluates a point: thread-safe; returns nullopt when it was cancelled (nothing to keep).
using PointEvaluator = std::function<std::optional<Margins>(LatticeIndex)>;

/// Evaluates a whole round: the margins of each point in order (nullopt: not evaluated), calling
/// `finished(k, margins)` (serialized) as point k finishes, and setting `interrupted` when the
/// round was cut short (then no further round runs). E.g. on the ranks of an MPI run
/// (parallel/task_executor.hpp), where each rank must see every round alike.
using RoundEvaluator = std::function<std::vector<std::optional<Margins>>(
    const std::vector<LatticeIndex>& points, const std::function<void(std::size_t, const Margins&)>& finished,
    bool& interrupted)>;

/// The C × C coarse sub-lattice of an R × R grid (corners included, as evenly spread as the
/// lattice allows).
std::vector<LatticeIndex> coarseLattice(int resolution, int coarse);

/// The points the next round adds. Each edge to split gets the lattice point nearest its middle,
/// or when that one is sampled, the unsampled lattice point along it nearest the middle; an edge
/// is split when its lattice extent max(|Δi|, |Δj|) exceeds 1 and either its ends disagree or
/// (whole_triangles) it belongs to a Delaunay triangle whose vertices disagree. Sorted, unique.
std::vector<LatticeIndex> refinementPoints(const std::map<LatticeIndex, Margins>& samples, bool whole_triangles = true);

/// Delaunay edges whose ends disagree and whose lattice extent exceeds 1 although every lattice
/// point along them is sampled (the triangulation joins past them): after sampling, the boundary
/// edges longer than a grid step. A diagnostic; the boundary is still located to the lattice there.
int unresolvedEdges(const std::map<LatticeIndex, Margins>& samples);

/// Runs the adaptive sampling. `known` points (from an interrupted run) are reused, not
/// re-evaluated; progress is called after each finished point (from a worker thread, serialized).
/// The points run on options.threads threads (a TaskExecutor of this process).
SamplerResult sampleAdaptively(const SamplerOptions& options, const PointEvaluator& evaluate,
                               const std::map<LatticeIndex, Margins>& known = {},
                               const std::function<void(const SamplerProgress&)>& progress = {});

/// The same with the rounds run by `evaluate_round` (options.threads and cancel are its business).
SamplerResult sampleAdaptively(const SamplerOptions& options, const RoundEvaluator& evaluate_round,
                               const std::map<LatticeIndex, Margins>& known = {},
                               const std::function<void(const SamplerProgress&)>& progress = {});

}  // namespace ejtune
