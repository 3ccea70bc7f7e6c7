// Robust tuning (SPEC §5 "Uncertainty", issue 12): when the arm carries an uncertainty, stage 2
// minimises the worst convergence time over the tuning scenarios × a small plant set — the two
// corners that matter (heaviest payload and links with the softest springs, lightest with the
// stiffest), then seeded random plants — and the result is verified on plants it was not tuned
// on (random ones of another seed, beside the corners again). What robustness costs is reported
// beside it: the gains a nominal tuning (the arm without its uncertainty) gives, and how those
// fare on the same plants.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/gain_set.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/plant_verification.hpp"
#include "tuner/tuning_cases.hpp"

namespace ejtune {

struct RobustOptions {
  int tuning_plants = 4;          ///< plants stage 2 tunes on: the two corners, then random ones
  int verification_plants = 8;    ///< plants of the verification: the corners, then random ones
  std::uint64_t plant_seed = 1;   ///< seed of the tuning plants; the verification's is plant_seed + 1
  bool compare_nominal = true;    ///< also tune the nominal plant alone and verify that on the plants
  /// After stage 2, its best gains run on this many more random plants (seed plant_seed + 2): the
  /// worst of them, when slower than the tuned worst case, joins the tuning plants and stage 2
  /// polishes on the larger set (one cutting-plane round of the minimax problem).
  int probe_plants = 12;
  /// The polish's budget (driver A alone) as a share of stage 2's per-driver evaluations (900 → 300).
  double refine_share = 1.0 / 3.0;
  /// Longest horizon of the nominal gains' runs on the plants [s]: gains that do not converge on
  /// a corner would otherwise each run to the verification's cap (240 s).
  double nominal_max_horizon = 60.0;
};

/// The plants stage 2 simulates on, owned: the concrete plants of a named plant set.
struct TuningPlants {
  std::vector<NamedPlant> named;
  std::vector<std::unique_ptr<ElasticJointPlant>> plants;
  /// The cases: every scenario on every plant.
  TuningCases cases(const std::vector<Scenario>& scenarios) const;
};

/// The first `count` plants of the set of `seed` (plantSet), built for `model`.
TuningPlants tuningPlants(const Arm& arm, DriveModel model, int count, std::uint64_t seed);

/// Every plant `tune` simulates on, in an order any process builds alike from the same arm and
/// options: the nominal plant, then (an uncertain arm) the tuning plants, the probe plants (the
/// random ones of seed + 2) and the verification plants (seed + 1). Under mpirun the ranks that
/// serve tune's runs hold the same list (case_runner.hpp).
struct TunePlantList {
  std::unique_ptr<ElasticJointPlant> nominal;
  TuningPlants tuning, probe, verification;
  std::vector<const ElasticJointPlant*> all() const;
};
TunePlantList tunePlantList(const Arm& arm, DriveModel model, const RobustOptions& options);

/// Where the nominal optimum stands beside the robust one.
struct NominalComparison {
  GainSet gains;                           ///< what `tune` gives on the arm without its uncertainty
  std::optional<double> nominal_worst_time;  ///< its worst t_c on the nominal plant (tuning scenarios)
  std::optional<PlantVerification> plants;  ///< the same gains on the verification plants
  std::string note;                        ///< when there is no comparison: why
};

struct RobustnessReport {
  std::vector<NamedPlant> tuning_plants;   ///< as stage 2 ended (a probed plant may have joined)
  std::optional<std::string> added_plant;  ///< the probed plant that joined, if one did
  std::optional<double> probe_worst_time;  ///< the worst t_c of stage 2's first best on the probe plants
  std::optional<PlantVerification> plants;  ///< the robust gains on the verification plants
  std::optional<double> robust_nominal_worst_time;  ///< the robust gains on the nominal plant (tuning scenarios)
  std::optional<NominalComparison> nominal;
  /// {"tuning_plants": [...], "verification": {…PlantVerification…}, "nominal_plant_worst_time",
  ///  "nominal_optimum": {"gains", "nominal_plant_worst_time", "verification"}, "cost"}.
  nlohmann::json toJson(const std::function<nlohmann::json(const GainSet&)>& gains_json) const;
  std::string briefReport() const;
};

}  // namespace ejtune
