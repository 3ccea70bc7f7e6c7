// Verification over plants (SPEC §5 "Uncertainty", `verify --plants N`): the gains on every
// scenario of the set, on N plants of an uncertain arm — first the corners that matter (the
// heaviest payload and links with the softest springs, then the lightest with the stiffest),
// then plants drawn uniformly from the parameter box with a seed — and the worst case over them.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "model/uncertainty.hpp"
#include "tuner/verification.hpp"

namespace ejtune {

struct NamedPlant {
  std::string name;  ///< "heaviest+softest", "lightest+stiffest", "random:SEED#K"
  PlantParameters parameters;
};

/// The first `count` plants of the set (see the header). `arm` must carry an uncertainty.
std::vector<NamedPlant> plantSet(const Arm& arm, int count, std::uint64_t seed);

struct PlantOutcome {
  NamedPlant plant;
  VerificationResult verification;
};

struct PlantVerification {
  std::vector<PlantOutcome> plants;
  int converged_plants = 0;               ///< plants on which every scenario converged
  int within_limits_plants = 0;           ///< plants on which every scenario stayed within the limits
  std::optional<double> worst_time;       ///< largest t_c over plants × scenarios (all converged)
  std::string worst_plant;                ///< where the worst t_c, or the first failure, is
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
  /// One row per plant: name, payload, scales, converged, worst t_c (CSV).
  std::string table() const;
};

/// The plant set's verdict from each plant's verification: counts, the worst t_c and where.
PlantVerification summarizePlants(std::vector<PlantOutcome> outcomes);

/// Runs verifyGains on each plant of `plants`, the `held_out` scenarios marked as such.
PlantVerification verifyOnPlants(const Arm& arm, DriveModel model, const GainSet& set,
                                 const std::vector<Scenario>& scenarios, const std::vector<NamedPlant>& plants,
                                 const VerificationOptions& options, ThreadPool& pool,
                                 const std::vector<Scenario>& held_out = {});

/// The same as one batch of plants × scenarios on an executor's ranks and threads (collective
/// under mpirun). A plant's `seconds` is then its runs' summed wall time.
PlantVerification verifyOnPlants(const Arm& arm, DriveModel model, const GainSet& set,
                                 const std::vector<Scenario>& scenarios, const std::vector<NamedPlant>& plants,
                                 const VerificationOptions& options, TaskExecutor& executor,
                                 const std::vector<Scenario>& held_out = {});

}  // namespace ejtune
