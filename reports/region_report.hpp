// `ejtune region` (SPEC §6, §8): where in a plane of parameters the sufficient conditions hold
// (theory), the infinite-dwell map contracts (static) and the full simulation converges
// (simulated), as polygons with areas and overlaps, from an adaptive sampling of the plane.
//
// Sampling runs in two stages on the same R × R lattice (region_sampler.hpp): the cheap verdicts
// (theory, static: microseconds to milliseconds a point) refine on their own boundaries, the
// simulated verdict (a full run a point) on its own, so that a simulation is spent only where the
// simulated boundary is. Every simulated point also gets the cheap verdicts.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "reports/region_axes.hpp"
#include "reports/region_geometry.hpp"
#include "reports/region_sampler.hpp"
#include "reports/region_verdicts.hpp"
#include "parallel/task_executor.hpp"

namespace ejtune {

/// The most points one stage of a region run evaluates (issue 25: --resolution 1000 --coarse 1000
/// asked for 10^6 in the first round, and the regions built from them ran out of memory): the
/// coarse round must fit (C ≤ 200), and refinement stops before a round that would pass it.
inline constexpr std::size_t kMaxRegionPoints = 40000;

/// One evaluated lattice point with the verdicts it has.
struct RegionSample {
  LatticeIndex index;
  double x = 0.0, y = 0.0;  ///< axis values
  std::optional<TheoryVerdict> theory;
  std::optional<StaticVerdict> static_map;
  std::optional<SimulatedVerdict> simulated;

  nlohmann::json toJson() const;
  /// Reads what toJson wrote. Throws std::exception on a malformed object.
  static RegionSample fromJson(const nlohmann::json& j);
};

struct RegionOptions {
  RegionAxis x, y;
  int resolution = 40;  ///< R: boundaries resolved as finely as an R × R grid
  int coarse = 9;       ///< first-round sub-lattice, C × C
  int threads = 2;
  bool split_boundary_triangles = true;  ///< see SamplerOptions
  /// The cheap verdicts, or empty to leave one out. Must be thread-safe.
  std::function<TheoryVerdict(const RegionSetting&)> theory;
  std::function<StaticVerdict(const RegionSetting&)> static_map;
  bool simulated = true;
  /// Integration budget of the region's runs, estimated before the first one where the arm is
  /// stiff (reports/region_cost.hpp): the steps of one simulate run by default.
  long max_steps = 20'000'000;
  /// Points of an earlier, interrupted run with the same settings: reused, not recomputed.
  std::vector<RegionSample> resumed;
  /// Called (serialized) with every newly finished point, e.g. to journal it.
  std::function<void(const RegionSample&)> on_sample;
  /// Called (serialized) after every finished point with the sampler's state.
  std::function<void(const std::string& stage, const SamplerProgress&)> progress;
  /// Notes (fewer threads than asked for), called whatever `progress` is. Unset: none.
  ProgressLine on_note;
  const std::atomic<bool>* cancel = nullptr;
  /// Where the points run: the ranks of an MPI run and their threads (then on_sample and progress
  /// are called on rank 0 alone). Empty: `threads` threads of this process.
  TaskExecutor* executor = nullptr;

  /// The first option out of its domain (region_options.cpp), named with its flag.
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("RegionOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "RegionOptions"); }
};

/// A sample as bytes and back, losslessly (MessagePack of toJson), to cross between ranks.
TaskCodec<RegionSample> regionSampleCodec();

/// One verdict's region.
struct VerdictRegion {
  bool evaluated = false;
  int samples = 0;              ///< points that carry this verdict
  int inside = 0;               ///< of them, inside
  PlaneRegion region;           ///< in axis units
  double area = 0.0;            ///< in axis units (x-unit × y-unit)
  double fraction = 0.0;        ///< of the plane's area
  nlohmann::json toJson() const;
};

struct RegionResult {
  RegionAxis x, y;
  int resolution = 0, coarse = 0;
  std::vector<RegionSample> samples;  ///< every point of this run, by lattice index
  VerdictRegion theory, static_map, simulated;
  double domain_area = 0.0;
  // Pairwise overlaps (areas, axis units).
  double theory_simulated = 0.0, static_simulated = 0.0, theory_static = 0.0;
  // The sampling's cost against the full grid.
  int simulations = 0;          ///< points with a simulated verdict (this run + resumed)
  int simulations_run = 0;      ///< run by this call
  int simulations_reused = 0;   ///< taken from the resumed points
  int cheap_points = 0;         ///< points with the cheap verdicts
  int full_grid = 0;            ///< R × R
  int rounds_cheap = 0, rounds_simulated = 0;
  int unresolved_edges = 0;     ///< boundary edges longer than a lattice step left (should be 0)
  bool point_budget_reached = false;  ///< a refinement round was left out at kMaxRegionPoints
  double simulation_seconds = 0.0;  ///< summed over the runs (CPU-side cost)
  double seconds = 0.0;         ///< wall time
  bool interrupted = false;

  /// Percentages of the overlaps ("the conditions cover X % of what converges"); NaN when the
  /// reference area is zero.
  double theoryCoversSimulated() const;   ///< |theory ∩ simulated| / |simulated|
  double staticCoversSimulated() const;   ///< |static ∩ simulated| / |simulated|
  double theoryInsideSimulated() const;   ///< |theory ∩ simulated| / |theory|
  double staticInsideSimulated() const;   ///< |static ∩ simulated| / |static|

  /// SPEC §8: {"theory": {"area"}, "static": {"area"}, "simulated": {"area"}, "overlap": {...}}
  /// plus the sampling's cost, the axes and coverage percentages.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// Samples the plane and builds the regions.
RegionResult runRegion(const RegionBase& base, const RegionOptions& options);

/// Builds the three regions and overlaps from samples (used by runRegion; exposed for tests).
void buildRegions(RegionResult& result);

}  // namespace ejtune
