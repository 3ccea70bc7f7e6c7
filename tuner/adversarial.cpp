#include "tuner/adversarial.hpp"

#include <cmath>
#include <limits>

namespace ejtune {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The polish scans 3 periods × 2 ramps for the incumbent and stage 2's alternatives, then driver A
// alone searches from the best.
constexpr int kPolishScanPeriods = 3;
constexpr int kPolishScanRamps = 2;

nlohmann::json optionalJson(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(); }

std::string timeText(const std::optional<double>& t) { return t ? std::to_string(*t) + " s" : "not converged"; }

// The slowest probe case: its index and t_c (∞ when it did not converge or broke a limit).
struct Slowest {
  std::size_t index = 0;
  double time = -1.0;
  int converged = 0;
};

Slowest slowestOf(const std::vector<ScenarioOutcome>& outcomes) {
  Slowest s;
  for (std::size_t k = 0; k < outcomes.size(); ++k) {
    const ScenarioOutcome& o = outcomes[k];
    const bool ok = o.converged && !(o.limit_excess > 1e-9);
    s.converged += ok ? 1 : 0;
    const double t = ok ? *o.convergence_time : kInfinity;
    if (t > s.time) s.time = t, s.index = k;
  }
  return s;
}

// Stage 2 again from the incumbent on the grown set, with a smaller budget.
void polish(const TuningCases& cases, Stage2Result& stage2, Stage2Options s2, const AdversarialOptions& options,
            double probe_time, const CaseRunner& runner) {
  s2.evaluations = std::max(1L, std::lround(options.refine_share * static_cast<double>(s2.evaluations)));
  s2.global = false;
  // The alternatives stay in the scan (the tuner's textbook loop): on a grown set it can beat a
  // polish that starts from the incumbent (iiwa7, strict: 1.40 s against 2.50 s on a hard pair).
  s2.scan_periods = kPolishScanPeriods;
  s2.scan_ramps = kPolishScanRamps;
  s2.max_cpu_seconds = options.refine_cpu_share * s2.max_cpu_seconds;
  s2.work_budget = options.refine_cpu_share * s2.work_budget;
  if (std::isfinite(probe_time)) s2.predicted_time = probe_time;
  stage2 = continueStage2(cases, stage2, s2, "workspace ", runner);
}

}  // namespace

nlohmann::json AdversarialRound::toJson() const {
  return {{"round", round},
          {"probed", probed},
          {"probe_converged", probe_converged},
          {"probe_worst_time", optionalJson(probe_worst)},
          {"tuned_worst_time", optionalJson(tuned_worst)},
          {"added", added.empty() ? nlohmann::json() : nlohmann::json(added)},
          {"rejected", rejected.empty() ? nlohmann::json() : nlohmann::json(rejected)},
          {"polished_worst_time", optionalJson(polished_worst)},
          {"evaluations", evaluations}};
}

nlohmann::json AdversarialReport::toJson() const {
  nlohmann::json j = nlohmann::json::array();
  for (const AdversarialRound& r : rounds) j.push_back(r.toJson());
  return {{"rounds", j}, {"added", static_cast<int>(added.size())}};
}

AdversarialReport adversarialRounds(TuningCases& cases, Stage2Result& stage2, const Stage2Options& s2,
                                    const AdversarialOptions& options, const CaseRunner& runner,
                                    const std::function<void(const std::string&)>& say) {
  AdversarialReport report;
  RunSettings run = s2.run;
  run.adaptive = false;
  run.min_horizon = run.max_horizon;  // runs end once converged is decided (stop_when_converged)
  for (int r = 1; r <= options.rounds; ++r) {
    if (s2.run.cancel && s2.run.cancel->load()) break;
    AdversarialRound round;
    round.round = r;
    round.tuned_worst = stage2.score.converged && stage2.score.within_limit ? stage2.score.worst_time : std::nullopt;
    const std::vector<Scenario> probe = workspaceSample(options.box, options.probe_pairs, options.seed * 1000 + r, "probe");
    const TuningCases probe_cases(cases.plants, probe);
    const std::vector<ScenarioOutcome> outcomes = runner.runAll(caseJobs(probe_cases, loopGains(stage2.best), run));
    const Slowest slowest = slowestOf(outcomes);
    round.probed = static_cast<int>(outcomes.size());
    round.probe_converged = slowest.converged;
    round.probe_worst = std::isfinite(slowest.time) ? std::optional(slowest.time) : std::nullopt;
    const double tuned = round.tuned_worst.value_or(kInfinity);
    bool worse = std::isfinite(tuned) && slowest.time > tuned + options.margin;
    if (worse) {
      Scenario added = probe_cases.scenario(slowest.index);
      added.origin = "workspace round " + std::to_string(r) + ": " + added.origin;
      round.added = added.origin;
      cases.scenarios.push_back(added);
      report.added.push_back(added);
      const Stage2Result incumbent = stage2;
      polish(cases, stage2, s2, options, slowest.time, runner);
      round.evaluations = stage2.evaluations - incumbent.evaluations;
      round.polished_worst = stage2.score.converged ? stage2.score.worst_time : std::nullopt;
      // A cut that no gains in reach satisfy (converged within every limit on the grown set) is
      // not kept: the incumbent stays, the pair is reported, and the rounds end. A torque limit
      // can make a large move infeasible for any gains; trading the given scenarios for it would
      // lose what was won (seed arm, medium K, torque-limited: 0/1 on the seed move after it).
      if (!(stage2.score.converged && stage2.score.within_limit)) {
        const long spent = stage2.evaluations - incumbent.evaluations;
        const double work = stage2.work - incumbent.work;
        stage2 = incumbent;
        stage2.evaluations += spent;
        stage2.work += work;
        cases.scenarios.pop_back();
        report.added.pop_back();
        round.rejected = round.added;
        round.added.clear();
        worse = false;  // ends the loop below
      }
    }
    if (say)
      say("workspace round " + std::to_string(r) + ": the incumbent on " + std::to_string(round.probed) +
          " fresh pairs: " + std::to_string(round.probe_converged) + " converged, slowest " +
          timeText(round.probe_worst) + " (tuned worst " + timeText(round.tuned_worst) + ")" +
          (worse                   ? "; added, polished to " + timeText(round.polished_worst)
           : !round.rejected.empty() ? "; the polish found no gains converging within the limits on it too: not added"
                                     : "; none added"));
    report.rounds.push_back(round);
    if (!worse) break;
  }
  return report;
}

}  // namespace ejtune
