// Stage 2 of tuning (SPEC §5): NLopt, derivative-free, on the simulated worst-case convergence
// time over the tuning scenarios (the full simulator, scenarios in parallel on a ThreadPool).
// First a scan in simulation over the period T and the ramp S with stage 1's gains and with
// alternative gain sets (the convergence time is multimodal in T — an update that comes while
// the elastic modes swing one way or the other — stage 1 knows nothing of torque peaks, which
// the ramp brings down, and its surrogate, linearized at q_d, can be far off for large motions). Then two drivers run side by side, each with its own NLopt object and incumbent (so
// each is deterministic for a given evaluation budget):
//   A: Subplex (LN_SBPLX) from the scan's best — Subplex only compares values, which suits an
//      objective with jumps (an update more or less, an overshoot touching the band);
//   B: Subplex from the best point of another T basin; or, where the surrogate misleads (no
//      scanned point converges on every scenario), CRS2 with local mutation (GN_CRS2_LM), a
//      global method, over the whole box, then Subplex from its best.
// Subplex is restarted from its best point while it improves and budget remains.
// Variables: ln K_P' (N), ln K_D (N), ln T (timer, either), S (when the ramp range is open),
// ln thr and the minimum dwell (velocity, either).
// A run ends as soon as it has converged for a whole settle window (t_c is then decided); in the
// scan also once it is outside the band past a cut-off (twice the best worst case so far + 1 s).
// The score of a candidate: the worst t_c when every scenario converges; otherwise the horizon
// plus a term that grows with the remaining error, so that the search still sees a slope; a
// commanded torque above the limit adds a penalty larger than any feasible score.
#pragma once

#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/progress_line.hpp"
#include "tuner/scenario_run.hpp"
#include "tuner/search_space.hpp"
#include "tuner/case_runner.hpp"
#include "tuner/tuning_cases.hpp"

namespace ejtune {

struct Stage2Options {
  SearchBounds bounds;                 ///< resolved (strict mode: K_P' lower bound already raised)
  UpdateTrigger::Kind trigger = UpdateTrigger::Kind::timer;
  RunSettings run;                     ///< tolerance, torque limit, integrator; max_horizon caps a run
  long evaluations = 900;              ///< per driver (the main, reproducible budget)
  /// Guard over both drivers in process CPU time, so that a loaded machine stops the search at
  /// the same point as an idle one (≈ half of it in wall time on 2 free cores).
  double max_cpu_seconds = 64.0;
  double max_seconds = 180.0;          ///< wall-time guard (a last resort on a starved machine)
  /// The stage's work budget: integrator steps × N², summed over every simulated run (the scan's
  /// rows and both drivers). Unlike the time guards it is the same on every machine and thread
  /// count, so the search ends at the same point: the scan may take scan_cpu_share of it, each
  /// driver half of what the scan left (all of it without driver B). Infinite: none.
  double work_budget = std::numeric_limits<double>::infinity();
  bool global = true;                  ///< run driver B beside A
  double predicted_time = 10.0;        ///< stage 1's prediction [s]: sets the scan's horizon
  /// Gain sets the scan covers beside stage 1's point, each over the same T × S grid (the tuner
  /// gives the textbook loop: a start the surrogate cannot mislead).
  std::vector<Candidate> alternatives;
  int scan_periods = 12;               ///< periods of the scan, geometric over the T range
  int scan_ramps = 7;                  ///< ramps of the scan: the first of 0, 0.3, 0.6, 1, 1.5, 2, 3 s in range
  double scan_runs = 260.0;            ///< simulations the scan may take (candidates × scenarios)
  double scan_cpu_share = 0.5;         ///< share of max_cpu_seconds the scan may take
  /// Maps every candidate the stage simulates to an admissible one (strict mode: the period
  /// raised to the dwell bound, dwell_bound.hpp); empty: every point of the box is admissible.
  std::function<Candidate(const Candidate&)> admit;
  bool progress = false;  ///< the scan's line and each driver's improvements to on_progress
  /// With progress: "tune: stage 2 ..." lines (serialized; from the drivers' threads).
  ProgressLine on_progress;
};

/// The simulated score of one candidate (see the header comment).
struct Stage2Score {
  double value = 0.0;
  bool converged = false;              ///< every tuning scenario converged
  bool within_limit = true;            ///< every peak within its limit (torque demanded, speed, spring torque)
  bool complete = true;                ///< every scenario was run (scoreCandidates' CPU deadline)
  std::optional<double> worst_time;    ///< when converged
  double horizon = 0.0;
  double work = 0.0;                   ///< integrator steps × N² over the candidate's runs
};

struct Stage2Driver {
  std::string algorithm;
  long evaluations = 0;
  double work = 0.0;                   ///< integrator steps × N² of its runs
  double best = 0.0;
  std::string stop;
  double seconds = 0.0;
  nlohmann::json toJson() const;
};

struct Stage2Result {
  Candidate best;
  Stage2Score score;
  Stage2Score start_score;             ///< stage 1's point as simulated
  std::vector<Stage2Score> alternative_scores;  ///< Stage2Options::alternatives as given, simulated
  long scanned = 0;                    ///< candidates of the T × S scan
  bool global_used = false;            ///< driver B ran the global method
  std::vector<Stage2Driver> drivers;
  long evaluations = 0;                ///< simulated candidates, all drivers and the ramp scan
  double work = 0.0;                   ///< integrator steps × N², every run of the stage
  double seconds = 0.0;
  nlohmann::json toJson() const;
};

/// Scores candidates on the cases (scenarios × plants) at a fixed horizon, every (candidate,
/// case) run one pool task. A run not started by `cpu_deadline` (process CPU seconds) is skipped and its
/// candidate's score is incomplete.
std::vector<Stage2Score> scoreCandidates(const TuningCases& cases, const std::vector<Candidate>& candidates, const RunSettings& run,
                                         double horizon, const CaseRunner& runner,
                                         double cpu_deadline = std::numeric_limits<double>::infinity());

/// Scores one candidate on the cases (fixed horizon, or adaptive up to run.max_horizon).
Stage2Score scoreCandidate(const TuningCases& cases, const Candidate& candidate, const RunSettings& run, double horizon,
                           bool adaptive, const CaseRunner& runner);

Stage2Result runStage2(const TuningCases& cases, const Candidate& start, const Stage2Options& options,
                       const CaseRunner& runner);

/// Stage 2 again from `before`'s best on (grown) cases, as the cutting-plane rounds run it; the
/// result accumulates `before`'s evaluations, work and time, keeps its start and alternative
/// scores, and lists its drivers followed by the new ones, named `label` + their algorithm.
Stage2Result continueStage2(const TuningCases& cases, const Stage2Result& before, const Stage2Options& options,
                            const std::string& label, const CaseRunner& runner);

}  // namespace ejtune
