// Gain tuning (SPEC §5): given an arm, its stiffness and a scenario set, the K_P, K_D, β, γ,
// update trigger and reference ramp that minimize the worst-case convergence time, subject to
// a torque limit on every scenario and, in strict mode, to the sufficient conditions (a)–(d)
// with the certified upper value of α.
//   stage 1: Ipopt on a smooth surrogate of the convergence time (stage1_ipopt.hpp);
//   stage 2: NLopt, derivative-free, on the simulated worst case (stage2_nlopt.hpp);
//   stage 3: verification in the full simulator on the tuning scenarios and on held-out ones.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/alpha.hpp"
#include "analysis/check.hpp"
#include "analysis/conditions.hpp"
#include "analysis/gain_set.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "tuner/scenario_set.hpp"
#include "tuner/search_space.hpp"
#include "tuner/stage1_ipopt.hpp"
#include "tuner/stage2_nlopt.hpp"
#include "tuner/surrogate.hpp"
#include "tuner/feasible_start.hpp"
#include "tuner/peak_prediction.hpp"
#include "tuner/robustness.hpp"
#include "tuner/verification.hpp"
#include "tuner/adversarial.hpp"
#include "tuner/dwell_bound.hpp"
#include "tuner/workspace.hpp"
#include "tuner/workspace_summary.hpp"

namespace ejtune {

enum class TuneMode { strict, relaxed };

/// The default work budget of stage 2 [integrator steps × N²]; see TuneOptions::stage2_work.
/// 1.2e8: ≈ 3.6e6 a second of one driver here, seed arm and iiwa7 alike (N² tracks the cost of a
/// step); the seed arm's searches end on their evaluation budgets first, the iiwa7's on this in
/// ≈ 23 s of wall time, well inside the CPU-time guard.
inline constexpr double kDefaultStage2Work = 1.2e8;
std::string toString(TuneMode mode);

struct TuneOptions {
  TuneMode mode = TuneMode::strict;       ///< strict: (a)–(d) imposed; relaxed: reported only
  UpdateTrigger::Kind trigger = UpdateTrigger::Kind::timer;  ///< the trigger kind to tune
  SurrogateKind surrogate = SurrogateKind::dwell;            ///< stage 1's model
  DriveModel model = DriveModel::reduced;
  double tolerance = 1e-3;                ///< convergence band [rad]
  /// Constraints on every tuning scenario (SPEC §5): demanded torque, link speed, spring torque.
  /// With a speed limit the reference ramps are speed-limited too (GainSet::ramp_speed).
  ActuatorLimits limits;
  std::optional<double> alpha;            ///< α to use (an upper bound); else computed, certified
  /// When computed: certified to a relative gap of 1e-3. The conditions carry a relative margin
  /// of that order (kp_margin), so a tighter bracket changes the gains by less than the margin,
  /// while on a 7-joint arm it costs the whole 8-s budget of the branch and bound.
  AlphaOptions alpha_options = [] {
    AlphaOptions a;
    a.relative_gap = 1e-3;
    return a;
  }();
  SearchBounds bounds;                    ///< defaults from K and B (search_space.hpp)
  bool tune_ramp = true;                  ///< the ramp is a variable (else fixed at bounds.ramp.lower)
  double kp_margin = 1e-3;                ///< strict: K_P ≥ α (1 + this) and β ≤ β_max (1 − this)
  int stage1_starts = 3;
  double stage1_seconds = 6.0;            ///< Ipopt CPU guard, all starts (iiwa7: 3 runs of ≈ 2.3 s end on their iteration limit)
  long stage2_evaluations = 900;          ///< per NLopt driver
  int scan_periods = 12;                  ///< stage 2's scan: periods ...
  int scan_ramps = 7;                     ///< ... and ramps
  /// Stage 2's work budget (Stage2Options::work_budget: integrator steps × N²), the budget that
  /// ends the search on the same point on every machine; the time budgets below are guards.
  double stage2_work = kDefaultStage2Work;
  double stage2_cpu_seconds = 90.0;       ///< stage 2's guard in process CPU time (iiwa7 spends ≈ 45 s of its work budget)
  double stage2_wall_seconds = 288.0;     ///< stage 2's wall-time guard, a last resort on a starved machine
  double stage2_band = 0.9;               ///< stage 2 asks for the band stage2_band · tolerance: a margin
                                          ///< that keeps the verified time off the edge of a jump
  double stage2_max_horizon = 60.0;       ///< longest simulated horizon inside stage 2 [s]
  bool global = true;                     ///< stage 2's global driver
  double max_horizon = 240.0;             ///< verification: longest horizon per scenario [s]
  unsigned threads = 0;                   ///< simulation threads (0: all cores)
  bool progress = false;                  ///< progress lines to on_progress
  /// With an uncertain arm: the plants of robust tuning and of its verification (robustness.hpp).
  RobustOptions robust;
  /// The workspace (SPEC §5): the box the adversarial rounds draw from (empty: the joint
  /// domain) and the rounds themselves (adversarial.hpp; its box is set from this one).
  std::optional<WorkspaceBox> workspace;
  /// Strict: every timer period at least ramp + the settle time of the slowest inner-loop mode
  /// (dwell_bound.hpp), so that the proof of (a)–(d), for iterations that reach rest, applies.
  bool settle_dwell = false;
  AdversarialOptions adversarial;
  /// The seed the held-out scenarios were drawn with (reported with their workspace summary).
  std::uint64_t held_out_seed = 2;
  /// Under mpirun: the ranks that serve tune's runs, holding `plants` (tunePlantList of this arm
  /// and these options); tune runs on rank 0. Both empty: this process's threads alone.
  TaskExecutor* executor = nullptr;
  const TunePlantList* plants = nullptr;
  /// Set to stop (Ctrl-C): the stage running ends at its next check, the result keeps what was
  /// finished (the best gains so far, unverified) and says where it stopped.
  const std::atomic<bool>* cancel = nullptr;

  /// With progress: receives every line of the run as the command line prints it: tune's own
  /// ("tune: ..."), α's ("alpha: ..."), stage 1's and 2's ("tune: stage 1 ...") and the
  /// verification's ("verify: ..."); from pool threads too, never two at once. Unset: no lines.
  ProgressLine on_progress;
  /// Notes whatever `progress` says ("ejtune: note: could start only 2 of 8 threads ..."). Unset: none.
  ProgressLine on_note;

  /// The first option out of its domain (tune_options.cpp), named with its flag.
  std::optional<OptionProblem> problem() const;
  /// Throws InputError("TuneOptions", 0, member, message) for problem().
  void validate() const { throwIfProblem(problem(), "TuneOptions"); }
};

struct TuneResult {
  TuneMode mode = TuneMode::strict;
  bool feasible = true;                   ///< false: strict and no admissible gains (see reason)
  std::string reason;                     ///< why not feasible
  GainSet gains;                          ///< the tuned set (γ included)
  ActuatorLimits limits;                  ///< the limits tuned for
  double alpha = 0.0;                     ///< α used by the conditions (upper value of the bracket)
  std::optional<AlphaResult> alpha_result;  ///< when computed here
  std::optional<CheckResult> check;       ///< `ejtune check` on the tuned gains (its JSON is "conditions")
  std::optional<Prediction> predicted;
  std::optional<PredictedPeaks> predicted_peaks;  ///< stage 1's point on the tuning scenarios (peak_prediction.hpp)
  std::optional<PredictedPeaks> tuned_peaks;      ///< the same prediction for the tuned gains
  std::optional<Stage1Result> stage1;
  std::optional<Stage2Result> stage2;
  std::optional<VerificationResult> verification;
  std::vector<Scenario> tuning_scenarios;  ///< the final tuning set: the given ones, then the adversarial rounds'
  std::optional<AdversarialReport> adversarial;  ///< the workspace rounds (adversarial.hpp)
  std::optional<WorkspaceSummary> workspace;     ///< the held-out workspace sample (verification's held-out pairs)
  std::optional<StrictClaim> claim;              ///< what is proven and what only simulated (dwell_bound.hpp)
  std::optional<RobustnessReport> robustness;  ///< an uncertain arm: the plants, the nominal optimum beside
  std::vector<std::string> warnings;      ///< everything a user must not miss (relaxed mode: failures)
  std::string interrupted;                ///< the stage the run was stopped in ("" when it ran to the end)
  double seconds = 0.0;

  /// SPEC §8: {"gains", "mode", "conditions" (exactly as `check` prints it), "predicted",
  /// "verification", + extras}.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// The "gains" object of SPEC §8 for a gain set.
nlohmann::json gainsJson(const GainSet& set);

/// Tunes. Never throws for an infeasible strict problem: the result says so (feasible = false).
TuneResult tune(const Arm& arm, const std::vector<Scenario>& scenarios,
                const std::vector<Scenario>& held_out, const TuneOptions& options);

}  // namespace ejtune
