// The workspace as the objective (SPEC §5 "The workspace"): a cutting-plane loop over
// start/target pairs, as robust tuning runs one over plants. Each round draws fresh pairs from
// the workspace box, runs the incumbent on them (stage 2's settings: a run ends once converged
// is decided), takes the slowest or a non-converging one, and when it is slower than the tuned
// worst case adds it to the tuning set and polishes stage 2 from the incumbent on the grown
// set. The simulation both ranks the pairs and confirms them: one short run of a pair costs
// less than the prediction a surrogate would need to be trusted on large motions.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tuner/case_runner.hpp"
#include "tuner/stage2_nlopt.hpp"
#include "tuner/tuning_cases.hpp"
#include "tuner/workspace.hpp"

namespace ejtune {

struct AdversarialOptions {
  WorkspaceBox box;              ///< where the probe pairs are drawn
  int rounds = 2;                ///< rounds at most (0: none)
  int probe_pairs = 24;          ///< fresh pairs per round
  std::uint64_t seed = 1;        ///< round r draws with seed·1000 + r (never the tuning or held-out seeds)
  double margin = 0.05;          ///< a probe joins when slower than the tuned worst by more [s]
  double refine_share = 0.25;    ///< each polish's evaluations, a share of stage 2's per driver
  double refine_cpu_share = 0.25;///< ... and of stage 2's CPU guard
};

struct AdversarialRound {
  int round = 0;
  int probed = 0;                   ///< pairs run
  int probe_converged = 0;
  std::optional<double> probe_worst;   ///< slowest probe's t_c (empty: one did not converge)
  std::optional<double> tuned_worst;   ///< the incumbent's worst on the tuning set before the round
  std::string added;                ///< the pair that joined ("" when none did: the loop ends)
  std::string rejected;             ///< a pair no polished gains converged on within the limits (not kept)
  std::optional<double> polished_worst;  ///< after the polish, on the grown set
  long evaluations = 0;             ///< the polish's simulated candidates
  nlohmann::json toJson() const;
};

struct AdversarialReport {
  std::vector<AdversarialRound> rounds;
  std::vector<Scenario> added;      ///< pairs added to the tuning set, in order
  nlohmann::json toJson() const;
};

/// Runs the rounds; `cases` grows by the added pairs and `stage2` holds the polished result
/// (its evaluations and drivers accumulate). `say` gets one line per round.
AdversarialReport adversarialRounds(TuningCases& cases, Stage2Result& stage2, const Stage2Options& s2,
                                    const AdversarialOptions& options, const CaseRunner& runner,
                                    const std::function<void(const std::string&)>& say);

}  // namespace ejtune
