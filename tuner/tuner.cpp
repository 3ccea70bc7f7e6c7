#include "tuner/sampled_gate.hpp"
#include "tuner/tuner.hpp"

#include "analysis/condition_alpha.hpp"
#include "model/sampling_rules.hpp"
#include "model/text_format.hpp"

#include "model/uncertain_plant.hpp"

#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/simulation_result.hpp"
#include "analysis/static_map.hpp"
#include "model/input_error.hpp"
#include "analysis/linearization.hpp"

namespace ejtune {

namespace {

using Clock = std::chrono::steady_clock;

// Most scenarios stage 1 evaluates; the worst ones at the start grid's best point are kept.
constexpr std::size_t kSurrogateScenarios = 8;

// Stage 2's integration budget per simulated second and radian per second of the plant's fastest
// rate, and its floor (reasons where they are used, in stage2Options).
constexpr double kStepsPerRadian = 2.0;
constexpr double kMinStepsPerSecond = 600.0;
// Stage 2's integrator tolerances (reason in stage2Options).
constexpr double kStage2Tolerance = 1e-6;
// The cutting-plane round of robust tuning (refineRobust): a probed plant joins when it is slower
// than the tuned worst case by more than this [s] (stage 2's t_c moves by ~10 ms with its
// tolerance); the polish scans 3 periods × 2 ramps around the best and may take this share of
// stage 2's CPU budget.
constexpr double kProbeMargin = 0.05;
constexpr int kRefineScanPeriods = 3;
constexpr int kRefineScanRamps = 2;
constexpr double kRefineCpuShare = 0.35;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Stage 2's scan horizon rests on stage 1's prediction; without one, this many seconds [s]: the
// seed arm's slowest strict optimum (low stiffness, relaxed) converges in about 8 s.
constexpr double kUnpredictedTime = 10.0;

// The fastest natural rate of the plants over the scenarios' starts and targets [rad/s].
double plantFastestRate(const TuningCases& cases) {
  double rate = 0.0;
  for (const ElasticJointPlant* plant : cases.plants)
    for (const Scenario& s : cases.scenarios)
      for (const Eigen::VectorXd* q : {&s.q0, &s.qd}) rate = std::max(rate, fastestRate(linearizePlant(*plant, *q)));
  return rate;
}

// A start for stage 2 when stage 1 found nothing: the middle of the motor-loop scales.
Candidate fallbackCandidate(const Arm& arm, const SearchBounds& b) {
  Candidate c;
  c.kp_over_beta = arm.drives.stiffness.cwiseMax(b.kp_lower).cwiseMin(b.kp_upper);
  c.kd = (2.0 * c.kp_over_beta.cwiseProduct(arm.drives.rotor_inertia).cwiseSqrt())
             .cwiseMax(b.kd_lower).cwiseMin(b.kd_upper);
  c.trigger.period = std::clamp(1.5, b.period.lower, b.period.upper);
  c.ramp = b.ramp.lower;
  return c;
}

// With a link speed limit, every candidate's ramps start speed-limited just below the limit:
// the link follows the cubic reference with a small lag and overshoot (iiwa7: its peak speed is
// the reference's to 1 %), so a reference at the limit itself would cross it by that much.
// Stage 2 then searches the fraction, stretchToLimits slows it down where a peak still breaks.
constexpr double kStartRampSpeed = 0.95;

Candidate withRampSpeed(Candidate c, const ActuatorLimits& limits) {
  if (limits.speed.size() == c.kd.size()) c.ramp_speed = kStartRampSpeed * limits.speed;
  return c;
}

// The textbook loop: the motor PD as stiff as the joint (K_P' = K), the rotor critically damped
// on it (K_D = 2√(K_P' B)), iterations of 1 s with a 0.5-s ramp. Stage 2 scans it beside stage
// 1's point: the surrogate is linearized at q_d and can be far off for large motions, this start
// cannot be misled (iiwa7: 1.0-1.4 s where stage 1's point took 2-5 s).
Candidate textbookCandidate(const Arm& arm, const SearchBounds& b) {
  Candidate c = fallbackCandidate(arm, b);
  c.trigger.period = std::clamp(1.0, b.period.lower, b.period.upper);
  c.ramp = std::clamp(0.5, b.ramp.lower, b.ramp.upper);
  return c;
}

std::string limitsText(const ActuatorLimits& limits) {
  std::string s;
  if (limits.torque.size()) s += "torque " + vectorText(limits.torque) + " Nm";
  if (limits.speed.size()) s += std::string(s.empty() ? "" : ", ") + "speed " + vectorText(limits.speed) + " rad/s";
  if (limits.spring_torque.size())
    s += std::string(s.empty() ? "" : ", ") + "spring torque " + vectorText(limits.spring_torque) + " Nm";
  return s.empty() ? "none" : s;
}

}  // namespace

std::string toString(TuneMode mode) { return mode == TuneMode::strict ? "strict" : "relaxed"; }

nlohmann::json gainsJson(const GainSet& set) {
  const bool velocity = set.trigger.kind != UpdateTrigger::Kind::timer;
  return {{"kp", toJsonArray(set.gains.kp)},
          {"kd", toJsonArray(set.gains.kd)},
          {"beta", set.gains.beta},
          {"gamma", set.gamma ? nlohmann::json(*set.gamma) : nlohmann::json()},
          {"trigger", toString(set.trigger.kind)},
          {"period", set.trigger.hasTimer() ? nlohmann::json(set.trigger.period) : nlohmann::json()},
          {"threshold", velocity ? nlohmann::json(set.trigger.threshold) : nlohmann::json()},
          {"min_dwell", velocity ? nlohmann::json(set.trigger.min_dwell) : nlohmann::json()},
          {"ramp", set.ramp},
          {"ramp_speed", set.ramp_speed.size() ? toJsonArray(set.ramp_speed) : nlohmann::json()}};
}

namespace {

using Say = std::function<void(const std::string&)>;

// Step 1: the α the conditions use, the upper value of the bracket (computed and certified
// unless given). False when strict tuning cannot go on (result.reason says why).
bool alphaStep(const Arm& arm, const TuneOptions& options, TuneResult& result, const Say& say) {
  const bool strict = options.mode == TuneMode::strict;
  if (options.alpha) {
    result.alpha = *options.alpha;
    say("α = " + std::to_string(result.alpha) + " (given)");
  } else {
    AlphaOptions alpha_options = options.alpha_options;
    alpha_options.progress = options.progress;
    alpha_options.on_progress = options.on_progress;
    result.alpha_result = computeAlpha(arm, alpha_options);
    const ConditionAlpha used = conditionAlpha(*result.alpha_result);  // analysis/condition_alpha.hpp
    result.alpha = used.value;
    say("α ∈ [" + std::to_string(result.alpha_result->lower) + ", " + std::to_string(result.alpha_result->upper) +
        "]" + (result.alpha_result->certified ? " (certified)" : " (not certified)"));
    if (!used.certified) {
      if (strict) {
        result.alpha = result.alpha_result->upper;  // reported as computed (+inf: null)
        result.feasible = false;
        result.reason = "α has no certified upper bound (" + result.alpha_result->stop_reason +
                        "), so (a) and (b) cannot be imposed; give --alpha or use --mode relaxed";
        return false;
      }
      result.warnings.push_back("α is not certified: the conditions use its lower bound " +
                                std::to_string(result.alpha));
    }
  }
  if (!std::isfinite(arm.drives.stiffness.minCoeff() / result.alpha) || !(result.alpha > 0.0))
    throw InputError(options.alpha ? "--alpha" : arm.source_file, 0, options.alpha ? "--alpha" : "gravity",
                     "α = " + formatNumber(result.alpha) +
                         (options.alpha ? ": too small, λ_min(K)/α overflows"
                                        : ": no gravity torque to learn (give --alpha to tune the loop anyway)"));
  return true;
}

// Step 2: the search box. Strict: K alone decides whether any γ, β exist (SPEC §4), and (b)
// K_P > α with (d) β < β_max(γ) raise the K_P/β floor. Empty when strict tuning is infeasible.
std::optional<SearchBounds> searchBox(const Arm& arm, const Eigen::VectorXd& K_conditions, const TuneOptions& options,
                                      TuneResult& result) {
  const Eigen::VectorXd& K = arm.drives.stiffness;
  SearchBounds bounds = resolveBounds(options.bounds, K, arm.drives.rotor_inertia);
  if (!options.tune_ramp) bounds.ramp.upper = bounds.ramp.lower;
  if (options.mode != TuneMode::strict) return bounds;
  const ConditionsResult for_k =
      checkConditions(K_conditions, {Eigen::VectorXd::Constant(K.size(), 2.0 * result.alpha), K, 0.1}, result.alpha);
  if (!for_k.feasible) {
    result.feasible = false;
    result.reason = for_k.why;
    return std::nullopt;
  }
  const double floor =
      result.alpha * (1.0 + options.kp_margin) / (for_k.beta_max_at_gamma * (1.0 - options.kp_margin));
  bounds.kp_lower = bounds.kp_lower.cwiseMax(floor);
  if ((bounds.kp_lower.array() > bounds.kp_upper.array()).any()) {
    result.feasible = false;
    result.reason = "(b) and (d) need K_P/β > α/β_max = " + std::to_string(floor) +
                    ", above the K_P/β range's upper end " + std::to_string(bounds.kp_upper.minCoeff()) +
                    " (give a wider --kp-range)";
    return std::nullopt;
  }
  return bounds;
}

// Step 3: stage 1, Ipopt on the surrogate; its point (or the fallback) is stage 2's start.
Candidate stage1Step(const Arm& arm, const Eigen::VectorXd& K_conditions, const SearchBounds& bounds,
                     Surrogate& surrogate, const TuneOptions& options, TuneResult& result, const Say& say) {
  Stage1Options s1;
  s1.strict = options.mode == TuneMode::strict;
  s1.alpha = result.alpha;
  s1.stiffness = K_conditions;
  s1.rotor_inertia = arm.drives.rotor_inertia;
  s1.bounds = bounds;
  s1.with_ramp = bounds.ramp.upper > bounds.ramp.lower;
  s1.starts = options.stage1_starts;
  s1.max_seconds = options.stage1_seconds;
  s1.progress = options.progress;
  s1.on_progress = options.on_progress;
  s1.cancel = options.cancel;
  const Candidate probe = fallbackCandidate(arm, bounds);
  surrogate.keepWorst({probe.kp_over_beta, probe.kd, probe.trigger.period, probe.ramp}, kSurrogateScenarios);
  result.stage1 = runStage1(surrogate, s1);
  Candidate start = withRampSpeed(result.stage1->found ? result.stage1->candidate : probe, options.limits);
  start.trigger.kind = options.trigger;
  say("stage 1 (Ipopt): predicted " + std::to_string(result.stage1->predicted_time) + " s with K_P/β " +
      vectorText(start.kp_over_beta) + ", K_D " + vectorText(start.kd) + ", T " +
      std::to_string(start.trigger.period) + " s, ramp " + std::to_string(start.ramp) + " s");
  return start;
}

// Stage 1 knows no peaks; the rigid robot on its first move predicts them (peak_prediction.hpp).
// Robust tuning: the worst over the plants.
PredictedPeaks predictedPeaks(const TuningCases& cases, const Candidate& candidate, const ActuatorLimits& limits,
                              const char* what, const Say& say) {
  PredictedPeaks p;
  for (const ElasticJointPlant* plant : cases.plants) p.takeWorst(predictPeaks(*plant, cases.scenarios, candidate));
  say(std::string("predicted peaks of ") + what + ": torque " + vectorText(p.torque) + " Nm, speed " +
      vectorText(p.speed) + " rad/s, spring torque " + vectorText(p.spring_torque) + " Nm" +
      (limits.any() ? (p.excess(limits) > 0 ? " (above a limit)" : " (within the limits)") : ""));
  return p;
}

// Step 4a: what stage 2 simulates with, and its budgets.
// Strict mode: every candidate's period raised to the dwell bound (tuner/dwell_bound.hpp).
Stage2Options stage2Options(const Arm& arm, const TuningCases& cases, const SearchBounds& bounds, const TuneOptions& options, const TuneResult& result,
                            const DwellBound* dwell, const Say& say) {
  Stage2Options s2;
  s2.bounds = bounds;
  s2.trigger = options.trigger;
  s2.run.tolerance = options.stage2_band * options.tolerance;
  // Stage 2 ranks candidates; stage 3 (1e-9) has the last word. At 1e-6 a run takes ~0.6 of the
  // steps of 1e-8 (RKF78; iiwa7: 10400 vs 16800 over 10 s) and t_c moves by ~10 ms of 3 s, well
  // inside what the band margin (stage2_band) covers.
  s2.run.absolute_tolerance = s2.run.relative_tolerance = kStage2Tolerance;
  // DOP853 with its stability step limit: at 1e-6 on the iiwa 3× fewer instructions than RKF78
  // with a 19× smaller update error (bench/integrator_bench, README); on the seed arm 1.5×.
  s2.run.integrator = Integrator::dop853;
  s2.run.limits = options.limits;
  // The controller the robot runs (SPEC §2): every search run is sampled at its rate and delay. The
  // search ranks on the noise-free sampled loop: each sample's noisy torque step excites the elastic
  // modes and costs the integrator ~4× the steps (iiwa7-fri: 0.61 s against 0.15 s for 10 s), for
  // a ranking that 1e-5 rad hardly moves. Verification runs the full controller, noise included.
  s2.run.sampling = arm.sampling;
  s2.run.sampling.position_noise = s2.run.sampling.quantization = 0.0;
  s2.run.stop_on_limit = options.limits.any();  // a candidate that breaks a limit is out: stop paying for it
  // Long enough for three settle windows of the longest period allowed.
  s2.run.max_horizon = std::min(options.max_horizon, std::max(options.stage2_max_horizon, 6.0 * bounds.period.upper));
  s2.evaluations = options.stage2_evaluations;
  s2.scan_periods = options.scan_periods;
  s2.scan_ramps = options.scan_ramps;
  s2.max_cpu_seconds = options.stage2_cpu_seconds;
  s2.max_seconds = options.stage2_wall_seconds;
  s2.work_budget = options.stage2_work;
  s2.global = options.global;
  s2.predicted_time = result.stage1->found ? result.stage1->predicted_time : kUnpredictedTime;
  // A candidate that needs far more steps than a sensible one is stiff or running away. Sensible
  // candidates take 0.3-1 steps per radian of the plant's fastest rate and simulated second (seed
  // arm: 302 rad/s, 100-300 steps/s; iiwa7: 2344 rad/s, 1000-3100 steps/s), so the budget is
  // twice that rate: steps/s are a property of the arm, not a constant. Never below the 600
  // steps/s the seed arm was calibrated with: on a softer arm the motor loop (K_P' up to 4K, the
  // damping K_D/B) sets the pace, not the plant (seed arm at K = 2100, 4500, 1500: 113 rad/s).
  const double fastest = plantFastestRate(cases);
  s2.run.max_steps_per_second = std::max(kMinStepsPerSecond, kStepsPerRadian * fastest);
  s2.run.stop_when_converged = true;  // stage 2 only needs t_c: a run ends once it is decided
  s2.run.cancel = options.cancel;
  say("stage 2: integration budget " + std::to_string(std::lround(s2.run.max_steps_per_second)) +
      " steps per simulated second (plant's fastest rate " + std::to_string(std::lround(fastest)) + " rad/s)");
  s2.alternatives.push_back(withRampSpeed(textbookCandidate(arm, bounds), options.limits));
  s2.alternatives.back().trigger.kind = options.trigger;
  s2.progress = options.progress;
  s2.on_progress = options.on_progress;
  if (dwell && !dwell->empty()) s2.admit = [dwell](const Candidate& c) { return dwell->admit(c); };
  return s2;
}

// Step 4b: with limits, starts within them — stage 1 knows no peaks, the textbook loop ignores
// them — by stretching each (tuner/feasible_start.hpp). The stretched ones join the scan beside
// the originals: the scan varies T and S over the same gains anyway, and a start that breaks a
// limit at its own T and S may still lead to the best basin (seed arm, medium K, torque limit
// 1571, 439, 1047: 4.60 s from both, 5.34 s from the stretched start alone).
void stretchStarts(const TuningCases& cases, const SearchBounds& bounds, const Candidate& start, Stage2Options& s2,
                   const CaseRunner& runner, const Say& say) {
  std::vector<Candidate> starts{start};
  starts.insert(starts.end(), s2.alternatives.begin(), s2.alternatives.end());
  const char* names[] = {"stage 1's start", "the textbook start"};
  for (std::size_t k = 0; k < starts.size(); ++k) {
    const StretchedStart stretched = stretchToLimits(cases, starts[k], bounds, s2.run, runner);
    say(std::string("stage 2: ") + names[std::min<std::size_t>(k, 1)] + " stretched " + std::to_string(stretched.rung) +
        " times to fit the limits (" +
        (stretched.within ? "within them" : "still " + std::to_string(100.0 * stretched.excess) + " % above") + ")");
    if (stretched.rung > 0) s2.alternatives.push_back(stretched.candidate);
  }
}

// Step 4c (an uncertain arm): one cutting-plane round of the minimax problem. Stage 2's best
// runs on probe plants it has not seen (random ones of another seed); the slowest, when slower
// than stage 2's worst case, joins the tuning plants and stage 2 polishes from the best on the
// larger set (a small scan, driver A alone). t_c is not monotone in the parameters (an extra
// iteration), so the worst plant of the box is seldom a corner (seed arm, medium K: 2.75 kg with
// nominal springs took 13.9 s where the corners took 10.0 s).
void refineRobust(const std::vector<Scenario>& scenarios, const TuneOptions& options, Stage2Options s2,
                  const TuningPlants& probe, TuningCases& cases, TuneResult& result, const CaseRunner& runner,
                  const Say& say) {
  const RobustOptions& r = options.robust;
  const long refine_evaluations = std::lround(r.refine_share * static_cast<double>(s2.evaluations));
  if (probe.plants.empty() || refine_evaluations <= 0 || !result.stage2->score.converged) return;
  // tunePlantList leaves the corners (tuned on already) out of the probe.
  RunSettings run = s2.run;
  run.adaptive = false;
  run.min_horizon = run.max_horizon;  // runs end once converged (stop_when_converged)
  const std::vector<ScenarioOutcome> outcomes =
      runner.runAll(caseJobs(probe.cases(scenarios), loopGains(result.stage2->best), run));
  const std::size_t m = scenarios.size();
  double worst = -1.0;
  std::size_t worst_plant = 0;
  for (std::size_t p = 0; p < probe.plants.size(); ++p)
    for (std::size_t k = p * m; k < (p + 1) * m; ++k) {
      const ScenarioOutcome& o = outcomes[k];
      const double t = o.converged && !(o.limit_excess > 1e-9) ? *o.convergence_time : kInfinity;
      if (t > worst) worst = t, worst_plant = p;
    }
  result.robustness->probe_worst_time = std::isfinite(worst) ? std::optional(worst) : std::nullopt;
  const double tuned = *result.stage2->score.worst_time;
  say("robust probe: stage 2's best on " + std::to_string(probe.plants.size()) + " more plants: worst " +
      (std::isfinite(worst) ? std::to_string(worst) + " s" : std::string("not converged")) + " on " +
      probe.named[worst_plant].name + " (tuned worst case " + std::to_string(tuned) + " s)");
  if (!(worst > tuned + kProbeMargin)) return;
  cases.plants.push_back(probe.plants[worst_plant].get());
  result.robustness->added_plant = probe.named[worst_plant].name;
  result.robustness->tuning_plants.push_back(probe.named[worst_plant]);
  s2.evaluations = refine_evaluations;
  s2.global = false;
  s2.alternatives.clear();
  s2.scan_periods = kRefineScanPeriods;
  s2.scan_ramps = kRefineScanRamps;
  s2.max_cpu_seconds = kRefineCpuShare * options.stage2_cpu_seconds;
  s2.work_budget = kRefineCpuShare * options.stage2_work;
  s2.predicted_time = std::isfinite(worst) ? worst : s2.predicted_time;
  result.stage2 = continueStage2(cases, *result.stage2, s2, "refine ", runner);
  say("robust refinement on " + std::to_string(cases.plants.size()) + " plants: worst simulated " +
      (result.stage2->score.worst_time ? std::to_string(*result.stage2->score.worst_time) + " s" : "not converged"));
}

// Step 4: stage 2 from stage 1's point (the starts stretched to the limits first), the robust
// cutting-plane round over plants (an uncertain arm), then the workspace rounds over pairs; the
// grown tuning set lands in result.tuning_scenarios.
// Step 4c: with a digital controller, starts within the sampled loop's margin (tuner/sampled_gate.hpp):
// the continuous-time optimum of stage 1 and the textbook loop are often unstable as sampled, and a
// search among infeasible points has no convergence time to follow.
void stabiliseStarts(const SampledGate& gate, const SearchBounds& bounds, Candidate& start, Stage2Options& s2,
                     const Say& say) {
  const double before = gate.radius(start);
  start = gate.stabilise(start, bounds);
  for (Candidate& c : s2.alternatives) c = gate.stabilise(c, bounds);
  say("stage 2: stage 1's point has ρ_sampled " + std::to_string(before) + ", the start " +
      std::to_string(gate.radius(start)) + " (margin " + std::to_string(gate.largestRadius()) + ")");
}

void searchStep(const Arm& arm, const TunePlantList& list, Candidate start, const SearchBounds& bounds,
                const WorkspaceBox& box, const DwellBound& dwell, const SampledGate* gate, TuningCases& cases,
                const TuneOptions& options, TuneResult& result, const CaseRunner& runner, const Say& say) {
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  const bool impose = options.mode == TuneMode::strict && options.settle_dwell;
  Stage2Options s2 = stage2Options(arm, cases, bounds, options, result, impose ? &dwell : nullptr, say);
  if (gate) stabiliseStarts(*gate, bounds, start, s2, say);
  if (options.limits.any()) stretchStarts(cases, bounds, start, s2, runner, say);
  const std::vector<Scenario> given = cases.scenarios;
  result.stage2 = runStage2(cases, start, s2, runner);
  if (!arm.uncertainty.empty() && !cancelled()) refineRobust(given, options, s2, list.probe, cases, result, runner, say);
  if (!cancelled() && options.adversarial.rounds > 0) {
    AdversarialOptions a = options.adversarial;
    a.box = box;
    result.adversarial = adversarialRounds(cases, *result.stage2, s2, a, runner, say);
  }
  result.tuning_scenarios = cases.scenarios;
}

// Step 5: β, γ from the best loop — the smallest β for which (b) holds, the best γ for K — and
// what `ejtune check --gamma γ --qd q_d --q0 q_0` prints for them (first scenario).
void splitAndCheck(const Arm& arm, const Eigen::VectorXd& K_conditions, const std::vector<Scenario>& scenarios,
                   const TuneOptions& options, TuneResult& result) {
  result.gains = splitGains(result.stage2->best, result.alpha, options.kp_margin);
  result.gains.gamma = checkConditions(K_conditions, result.gains.gains, result.alpha).gamma;
  result.gains.sampling = arm.sampling;  // the gains file records the controller they were tuned for
  CheckOptions check;
  const bool computed_here = result.alpha_result.has_value();
  const bool certified = computed_here && result.alpha_result->certified;
  if (computed_here && !certified)
    check.alpha_options = options.alpha_options;  // let check compute and judge it, as `ejtune check` does
  else
    check.alpha = result.alpha;
  check.conditions.gamma = result.gains.gamma;
  check.q_desired = scenarios.front().qd;
  check.q0 = scenarios.front().q0;
  check.static_map.tolerance = options.tolerance;
  result.check = runCheck(arm, result.gains.gains, check);
  if (certified) {  // α was computed (and certified) here, not given: say so as check would
    result.check->alpha_source = "computed";
    result.check->alpha_lower = result.alpha_result->lower;
    result.check->alpha_upper = result.alpha_result->upper;
    result.check->alpha_certified = result.alpha_result->certified;
    result.check->alpha_details = result.alpha_result->toJson();
  }
}

// Step 7: what the verification means — strict: infeasible unless every tuning scenario
// converges within every limit; warnings for everything a user must not miss.
void judgeVerification(const TuneOptions& options, TuneResult& result) {
  const bool strict = options.mode == TuneMode::strict;
  const ConditionsResult& conditions = result.check->conditions;
  // Strict feasibility is judged on the given scenarios; the pairs the adversarial rounds added
  // are the workspace's hardest found, and a failure there is a warning, as on the held-out ones.
  const std::size_t given = result.tuning_scenarios.size() - (result.adversarial ? result.adversarial->added.size() : 0);
  const std::vector<ScenarioOutcome>& all = result.verification->outcomes;
  const VerificationSummary tuning = summarize({all.begin(), all.begin() + static_cast<long>(given)});
  const VerificationSummary added =
      summarize({all.begin() + static_cast<long>(given), all.begin() + static_cast<long>(result.tuning_scenarios.size())});
  const VerificationSummary held = result.verification->heldOut();
  auto count = [](int bad, int of, const std::string& what) {
    return std::to_string(bad) + " of " + std::to_string(of) + " " + what;
  };
  if (strict && !conditions.all_hold) {  // cannot happen by construction; never hide it
    result.feasible = false;
    result.reason = "the tuned gains violate the conditions: " + conditions.briefReport();
  }
  if (strict && tuning.within_limits < tuning.scenarios) {
    result.feasible = false;
    result.reason = "no gains satisfying (a)–(d) were found that keep every peak within the actuator limits "
                    "on every tuning scenario (" + std::to_string(tuning.within_limits) + "/" +
                    std::to_string(tuning.scenarios) + " within: " + limitsText(options.limits) + ")";
  }
  if (strict && result.feasible && !tuning.allConverged()) {
    result.feasible = false;
    result.reason = "no gains satisfying (a)–(d) were found that converge on every tuning scenario (" +
                    std::to_string(tuning.converged) + "/" + std::to_string(tuning.scenarios) + ")";
  }
  if (!strict && !conditions.all_hold)
    result.warnings.push_back("relaxed: the sufficient conditions do not hold (" + conditions.briefReport() +
                              "); convergence rests on the simulations alone");
  const std::string above = "go above an actuator limit (torque, speed or spring torque)";
  if (!tuning.allConverged())
    result.warnings.push_back(count(tuning.scenarios - tuning.converged, tuning.scenarios, "tuning scenarios did not converge"));
  if (tuning.within_limits < tuning.scenarios)
    result.warnings.push_back(count(tuning.scenarios - tuning.within_limits, tuning.scenarios, "tuning scenarios " + above));
  if (added.scenarios && !added.allConverged())
    result.warnings.push_back(count(added.scenarios - added.converged, added.scenarios,
                                    "pairs the workspace rounds added did not converge"));
  if (added.scenarios && added.within_limits < added.scenarios)
    result.warnings.push_back(count(added.scenarios - added.within_limits, added.scenarios,
                                    "pairs the workspace rounds added " + above));
  if (held.scenarios && !held.allConverged())
    result.warnings.push_back(count(held.scenarios - held.converged, held.scenarios, "held-out scenarios did not converge"));
  if (held.scenarios && held.within_limits < held.scenarios)
    result.warnings.push_back(count(held.scenarios - held.within_limits, held.scenarios, "held-out scenarios " + above));
}

// Step 7b: the held-out workspace sample's statistics, what strict claims (proven, or simulated
// on N pairs), and the warning for actuators without limits.
void judgeWorkspace(const TuneOptions& options, const WorkspaceBox& box, const DwellBound& dwell, TuneResult& result,
                    const Say& say) {
  std::vector<ScenarioOutcome> held;
  for (const ScenarioOutcome& o : result.verification->outcomes)
    if (o.held_out) held.push_back(o);
  if (!held.empty()) {
    result.workspace = summarizeWorkspace(held, options.held_out_seed, box.source);
    say(result.workspace->briefReport());
  }
  const bool certified = !result.alpha_result || result.alpha_result->certified;
  result.claim = strictClaim(options.mode == TuneMode::strict, result.check->conditions.all_hold, certified, result.gains,
                             dwell, result.workspace ? result.workspace->pairs : 0,
                             result.workspace ? result.workspace->converged : 0);
  if (const auto w = unboundedActuatorWarning(options.limits, result.workspace.value_or(WorkspaceSummary{})))
    result.warnings.push_back(*w);
}

}  // namespace

namespace {

// verifyGains through the runner: across ranks when tune's runs are served (case_runner.hpp).
VerificationResult verifyWith(const CaseRunner& runner, const ElasticJointPlant& plant, const GainSet& set,
                              const std::vector<Scenario>& tuning, const std::vector<Scenario>& held_out,
                              const VerificationOptions& v) {
  if (!runner.distributed()) return verifyGains(plant, set, tuning, held_out, v, runner.pool());
  const auto start = std::chrono::steady_clock::now();
  std::vector<CaseJob> jobs;
  for (const Scenario& s : tuning) jobs.push_back({&plant, set, s, v.run, false});
  for (const Scenario& s : held_out) jobs.push_back({&plant, set, s, v.run, true});
  VerificationResult result;
  result.limits = v.run.limits;
  result.tolerance = v.run.tolerance;
  result.outcomes = runner.runAll(jobs);
  if (v.progress)
    for (const ScenarioOutcome& o : result.outcomes) sayLine(v.on_progress, "verify: " + o.briefReport());
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

// verifyOnPlants on the list's verification plants, through the runner.
PlantVerification verifyOnListPlants(const CaseRunner& runner, const TuningPlants& plants, const GainSet& set,
                                     const std::vector<Scenario>& scenarios, const std::vector<Scenario>& held_out,
                                     const VerificationOptions& v) {
  std::vector<PlantOutcome> outcomes;
  for (std::size_t k = 0; k < plants.plants.size(); ++k)
    outcomes.push_back({plants.named[k], verifyWith(runner, *plants.plants[k], set, scenarios, held_out, v)});
  return summarizePlants(std::move(outcomes));
}

// Step 8 (an uncertain arm): the robust gains on the verification plants — the corners again and
// random plants of another seed than the tuning ones — on every tuning and held-out scenario.
void verifyRobust(const TunePlantList& list, const std::vector<Scenario>& scenarios, const std::vector<Scenario>& held_out,
                  const VerificationOptions& v, TuneResult& result, const CaseRunner& runner, const Say& say) {
  RobustnessReport& r = *result.robustness;
  r.robust_nominal_worst_time = result.verification->tuning().worst_time;
  r.plants = verifyOnListPlants(runner, list.verification, result.gains, scenarios, held_out, v);
  say("robust verification: " + r.plants->briefReport());
}

// Step 9: the nominal optimum beside the robust one — `tune` on the arm without its uncertainty
// (its own α and K), then those gains on the same verification plants, each run capped at
// nominal_max_horizon (gains that fail on a corner would otherwise run to the cap of 240 s).
void compareNominal(const Arm& arm, const TunePlantList& list, const std::vector<Scenario>& scenarios,
                    const std::vector<Scenario>& held_out, const TuneOptions& options, const VerificationOptions& v,
                    TuneResult& result, const CaseRunner& runner, const Say& say) {
  Arm nominal_arm = arm;
  nominal_arm.uncertainty = Uncertainty{};
  TuneOptions o = options;
  o.progress = false;
  o.robust.compare_nominal = false;
  o.plants = &list;  // its nominal plant is this list's (the served one under mpirun)
  say("nominal optimum: tuning the nominal plant alone, for comparison");
  const TuneResult nominal = tune(nominal_arm, scenarios, held_out, o);
  NominalComparison c;
  if (!nominal.feasible || !nominal.verification) {
    c.note = nominal.feasible ? "not finished (" + nominal.interrupted + ")" : "no solution: " + nominal.reason;
    result.robustness->nominal = c;
    return;
  }
  c.gains = nominal.gains;
  c.nominal_worst_time = nominal.verification->tuning().worst_time;
  VerificationOptions capped = v;
  capped.run.max_horizon = std::min(v.run.max_horizon, options.robust.nominal_max_horizon);
  c.plants = verifyOnListPlants(runner, list.verification, nominal.gains, scenarios, held_out, capped);
  say("nominal optimum on the verification plants: " + c.plants->briefReport());
  result.robustness->nominal = std::move(c);
}

// Robust strict tuning: infeasible unless the gains converge within every limit on every tuning
// scenario of both corners (the first two verification plants, tuned on as well); a random plant
// that fails is a warning.
void judgeRobust(const TuneOptions& options, TuneResult& result) {
  const PlantVerification& p = *result.robustness->plants;
  for (std::size_t k = 0; k < p.plants.size(); ++k) {
    const VerificationSummary tuning = p.plants[k].verification.tuning();
    const bool ok = tuning.allConverged() && tuning.allWithinLimits();
    if (k < 2 && !ok && options.mode == TuneMode::strict && result.feasible) {
      result.feasible = false;
      result.reason = "no gains satisfying (a)–(d) were found that converge within the limits on every tuning "
                      "scenario of the corner plant " + p.plants[k].plant.name;
    }
  }
  if (p.converged_plants < static_cast<int>(p.plants.size()))
    result.warnings.push_back(std::to_string(static_cast<int>(p.plants.size()) - p.converged_plants) + " of " +
                              std::to_string(p.plants.size()) +
                              " verification plants did not converge on every scenario (first: " + p.worst_plant + ")");
  if (p.within_limits_plants < static_cast<int>(p.plants.size()))
    result.warnings.push_back(std::to_string(static_cast<int>(p.plants.size()) - p.within_limits_plants) + " of " +
                              std::to_string(p.plants.size()) + " verification plants go above an actuator limit");
}

// Steps 6–9: stage 3, the full simulator on the final tuning set and the held-out pairs; what the
// result means; an uncertain arm's plants and the nominal optimum beside it. Ctrl-C keeps the
// tuned gains and marks the verification incomplete.
void verifyStep(const Arm& arm, const TunePlantList& list, const std::vector<Scenario>& held_out,
                const WorkspaceBox& box, const DwellBound& dwell, const TuneOptions& options, TuneResult& result,
                const CaseRunner& runner, const Say& say) {
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  const char* incomplete = "in verification (the tuned gains are kept, their verification is incomplete)";
  const std::vector<Scenario>& tuning_set = result.tuning_scenarios;
  VerificationOptions v;
  v.run.tolerance = options.tolerance;
  v.run.limits = options.limits;
  v.run.sampling = arm.sampling;
  v.run.max_horizon = options.max_horizon;
  v.progress = options.progress;
  v.on_progress = options.on_progress;
  v.run.cancel = options.cancel;
  result.verification = verifyWith(runner, *list.nominal, result.gains, tuning_set, held_out, v);
  say(result.verification->briefReport());
  if (cancelled()) return void(result.interrupted = incomplete);

  judgeVerification(options, result);
  judgeWorkspace(options, box, dwell, result, say);
  if (arm.uncertainty.empty()) return;
  verifyRobust(list, tuning_set, held_out, v, result, runner, say);
  if (cancelled()) return void(result.interrupted = incomplete);
  judgeRobust(options, result);
  if (options.robust.compare_nominal) compareNominal(arm, list, tuning_set, held_out, options, v, result, runner, say);
  if (cancelled()) result.robustness->nominal.reset();  // a comparison cut short compares nothing
}

}  // namespace

TuneResult tune(const Arm& arm, const std::vector<Scenario>& scenarios,
                const std::vector<Scenario>& held_out, const TuneOptions& options) {
  const auto t0 = Clock::now();
  const Say say = [&](const std::string& line) {
    if (options.progress) sayLine(options.on_progress, "tune: " + line);
  };
  auto finish = [&](TuneResult& r) {
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  };
  TuneResult result;
  result.mode = options.mode;
  result.limits = options.limits;
  // The conditions' K: the softest springs of an uncertain arm, (1 − r_K) K, with α the sup over
  // the set (computeAlpha): the worst case of every plant (analysis/check.hpp). = K when certain.
  const Eigen::VectorXd K_conditions = softestStiffness(arm);

  if (!alphaStep(arm, options, result, say)) return finish(result);
  const std::optional<SearchBounds> bounds = searchBox(arm, K_conditions, options, result);
  if (!bounds) return finish(result);

  // Every plant of the run (the served list under mpirun); robust tuning: stage 2 and the feasible
  // starts simulate every scenario on the tuning plants (robustness.hpp), stage 1's surrogate and
  // the check stay on the nominal plant.
  const TunePlantList own = options.plants ? TunePlantList{} : tunePlantList(arm, options.model, options.robust);
  const TunePlantList& list = options.plants ? *options.plants : own;
  const ElasticJointPlant& plant = *list.nominal;
  const bool robust = !arm.uncertainty.empty();
  TuningCases cases = robust ? list.tuning.cases(scenarios) : TuningCases(plant, scenarios);
  if (robust) {
    result.robustness = RobustnessReport{};
    result.robustness->tuning_plants = list.tuning.named;
  }
  ThreadPool pool(options.threads, options.on_note);
  const CaseRunner runner = options.executor ? CaseRunner(pool, *options.executor, list.all()) : CaseRunner(pool);
  say(std::to_string(scenarios.size()) + " tuning scenarios" +
      (robust ? " on " + std::to_string(cases.plants.size()) + " plants" : std::string()) + ", " +
      std::to_string(held_out.size()) + " held out, " + std::to_string(pool.size()) + " threads, mode " +
      toString(options.mode));

  Surrogate surrogate(plant, scenarios, options.tolerance, options.surrogate,
                      [&arm](const IterativeGains& gains, const Eigen::VectorXd& q_desired) {
                        return rhoLocal(arm, gains, q_desired);
                      });
  surrogate.setSampling(arm.sampling);  // stage 1 predicts the sampled loop when the robot samples
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };
  if (cancelled()) return result.interrupted = "before stage 1", finish(result);
  Candidate start = stage1Step(arm, K_conditions, *bounds, surrogate, options, result, say);
  if (cancelled()) {  // stage 1's point is what there is: kept, unsimulated
    result.interrupted = "after stage 1";
    result.stage2 = Stage2Result{};
    result.stage2->best = start;
    splitAndCheck(arm, K_conditions, scenarios, options, result);
    return finish(result);
  }
  result.predicted_peaks = predictedPeaks(cases, start, options.limits, "stage 1's point", say);

  // Strict: a timer period must let the slowest inner-loop mode settle (tuner/dwell_bound.hpp).
  // The claim reports the bound in every mode; strict with --dwell settle imposes it.
  const WorkspaceBox box = options.workspace.value_or(jointDomainBox(arm));
  const DwellBound dwell(plant, scenarios, box);
  // A digital controller: candidates whose sampled loop is not stable with a margin at those rest
  // points are infeasible, in both modes (tuner/sampled_gate.hpp).
  std::shared_ptr<const SampledGate> gate;
  if (arm.sampling.sampled()) {
    gate = std::make_shared<const SampledGate>(dwell.linearizations(), arm.sampling);
    cases.sampled_excess = [gate](const Candidate& c) { return gate->excess(c); };
    say("sampled loop (" + samplingText(arm.sampling) + "): every candidate must have ρ_sampled ≤ " +
        std::to_string(gate->largestRadius()) + " at " + std::to_string(gate->restPoints()) + " rest points");
  }
  searchStep(arm, list, start, *bounds, box, dwell, gate.get(), cases, options, result, runner, say);
  if (cancelled()) result.interrupted = "in stage 2 (the best candidate simulated so far is kept, unverified)";
  say("stage 2 (NLopt): worst simulated " +
      (result.stage2->score.worst_time ? std::to_string(*result.stage2->score.worst_time) + " s" : "not converged") +
      " after " + std::to_string(result.stage2->evaluations) + " candidates");

  splitAndCheck(arm, K_conditions, scenarios, options, result);
  if (gate && result.interrupted.empty() && gate->excess(result.stage2->best) > 0.0) {
    // No candidate the search reached is stable as sampled: nothing to verify or deploy.
    result.feasible = false;
    result.reason = "no gains found whose loop is stable as sampled (" + samplingText(arm.sampling) +
                    "): the best has ρ_sampled " + std::to_string(gate->radius(result.stage2->best)) + " > " +
                    std::to_string(gate->largestRadius()) + "; `ejtune check` gives the lowest stable rate" +
                    (arm.drives.damping.isZero() && arm.drives.link_friction.isZero()
                         ? "; the arm's joints have no damping, and an undamped elastic mode is damped only "
                           "through the motor, which the sampled loop's lag can undo (joints.damping)"
                         : "");
    return finish(result);
  }
  result.predicted = surrogate.predict(result.gains);
  result.tuned_peaks = predictedPeaks(cases, result.stage2->best, options.limits, "the tuned gains", say);

  if (!result.interrupted.empty()) return finish(result);
  verifyStep(arm, list, held_out, box, dwell, options, result, runner, say);
  return finish(result);
}

nlohmann::json TuneResult::toJson() const {
  nlohmann::json j;
  j["mode"] = toString(mode);
  j["feasible"] = feasible;
  j["reason"] = feasible ? nlohmann::json() : nlohmann::json(reason);
  if (stage2 && (feasible || verification)) j["gains"] = gainsJson(gains);
  j["alpha"] = alpha;
  j["limits"] = limitsJson(limits);
  if (alpha_result) j["alpha_bracket"] = alpha_result->toJson();
  j["conditions"] = check ? check->toJson() : nlohmann::json();
  j["predicted"] = predicted ? predicted->toJson() : nlohmann::json();
  if (predicted && tuned_peaks) j["predicted"]["peaks"] = tuned_peaks->toJson(limits);
  if (stage1 && predicted_peaks) j["stage1_predicted_peaks"] = predicted_peaks->toJson(limits);
  j["verification"] = verification ? verification->toJson() : nlohmann::json();
  if (verification && workspace) j["verification"]["workspace"] = workspace->toJson();
  j["tuning_scenarios"] = static_cast<int>(tuning_scenarios.size());
  j["adversarial"] = adversarial ? adversarial->toJson() : nlohmann::json();
  j["claim"] = claim ? claim->toJson() : nlohmann::json();
  j["robustness"] = robustness ? robustness->toJson(gainsJson) : nlohmann::json();
  j["stages"] = {{"ipopt", stage1 ? stage1->toJson() : nlohmann::json()},
                 {"nlopt", stage2 ? stage2->toJson() : nlohmann::json()}};
  j["warnings"] = warnings;
  j["interrupted"] = interrupted.empty() ? nlohmann::json() : nlohmann::json(interrupted);
  j["seconds"] = seconds;
  return j;
}

std::string TuneResult::briefReport() const {
  std::ostringstream s;
  s << "tune (" << toString(mode) << "): ";
  if (!feasible) {
    s << "no solution: " << reason;
    return s.str();
  }
  if (!interrupted.empty()) {
    s << "interrupted " << interrupted;
    if (!stage2) return s.str();
    s << "; so far: ";
  }
  s << "K_P " << vectorText(gains.gains.kp) << ", K_D " << vectorText(gains.gains.kd) << ", β " << gains.gains.beta
    << ", γ " << gains.gamma.value_or(0.0) << ", " << toString(gains.trigger.kind);
  if (gains.trigger.hasTimer()) s << " T " << gains.trigger.period << " s";
  if (gains.trigger.kind != UpdateTrigger::Kind::timer)
    s << " thr " << gains.trigger.threshold << " min dwell " << gains.trigger.min_dwell << " s";
  s << ", ramp " << gains.ramp << " s";
  if (gains.ramp_speed.size()) s << " at most " << vectorText(gains.ramp_speed) << " rad/s";
  if (verification) s << "\n" << verification->briefReport();
  if (workspace) s << "\n" << workspace->briefReport();
  if (claim) s << "\nclaim: " << claim->statement;
  if (robustness) s << "\n" << robustness->briefReport();
  for (const auto& w : warnings) s << "\nWARNING: " << w;
  return s.str();
}

std::string TuneResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  s << "α = " << alpha << "\n";
  if (check) s << check->fullReport() << "\n";
  if (predicted) s << predicted->briefReport() << "\n";
  if (stage1) s << "stage 1 (Ipopt): " << stage1->runs << " runs, " << stage1->evaluations << " surrogate evaluations, "
                << stage1->seconds << " s, predicted " << stage1->predicted_time << " s\n";
  if (stage2) {
    s << "stage 2 (NLopt): " << stage2->evaluations << " simulated candidates, " << stage2->seconds << " s\n";
    for (const auto& d : stage2->drivers)
      s << "  " << d.algorithm << ": " << d.evaluations << " evaluations, best " << d.best << ", stopped: " << d.stop << "\n";
  }
  if (verification) s << verification->fullReport() << "\n";
  if (robustness && robustness->plants) s << "robust gains, " << robustness->plants->fullReport();
  if (robustness && robustness->nominal && robustness->nominal->plants)
    s << "nominal optimum, " << robustness->nominal->plants->fullReport();
  s << "(" << seconds << " s)";
  return s.str();
}

}  // namespace ejtune
