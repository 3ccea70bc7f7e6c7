#include "tuner/stage2_nlopt.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "analysis/simulator.hpp"

namespace ejtune {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kScanCutoff = 2.0;  // the scan's cut-off: twice the best worst case (+ 1 s)
// The ramp speed as a fraction of the link speed limit (a variable when the arm has one): at 1
// the motor reference moves at the limit itself, so the link, which lags and overshoots it a
// little, may cross it; below a quarter the first move takes 6 t_min, slower than any start.
constexpr Range kRampSpeedScale{0.25, 1.0};
// The scan's ramps [s]: a step, then lengths that span the elastic periods of the arms seen
// (seed: 0.2-0.6 s, iiwa7: 0.1-0.3 s) up to the longest move worth waiting for.
constexpr double kScanRamps[] = {0.0, 0.3, 0.6, 1.0, 1.5, 2.0, 3.0};
// Two scanned points are one basin when their periods differ by less than e^0.25 (28 %) and
// their ramps by less than 0.25 s: closer than that, Subplex's first steps (0.15 in ln T, 0.3 s)
// reach one from the other.
constexpr double kBasinLogPeriod = 0.25;
constexpr double kBasinRamp = 0.25;

// CPU time of the whole process (every thread) [s].
double processCpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// z ↔ candidate.
class Encoding {
 public:
  Encoding(int n, const SearchBounds& b, UpdateTrigger::Kind trigger, const Eigen::VectorXd& speed_limit,
           std::function<Candidate(const Candidate&)> admit = {})
      : n_(n), b_(b), trigger_(trigger), speed_limit_(speed_limit), admit_(std::move(admit)) {
    for (int i = 0; i < n; ++i) add(std::log(b.kp_lower[i]), std::log(b.kp_upper[i]), 0.3);
    for (int i = 0; i < n; ++i) add(std::log(b.kd_lower[i]), std::log(b.kd_upper[i]), 0.3);
    if (trigger != UpdateTrigger::Kind::velocity && b.period.upper > b.period.lower) period_ = add(std::log(b.period.lower), std::log(b.period.upper), 0.15);
    if (b.ramp.upper > b.ramp.lower) ramp_ = add(b.ramp.lower, b.ramp.upper, 0.3);
    if (trigger != UpdateTrigger::Kind::timer && b.threshold.upper > b.threshold.lower)
      threshold_ = add(std::log(b.threshold.lower), std::log(b.threshold.upper), 0.5);
    if (trigger != UpdateTrigger::Kind::timer && b.min_dwell.upper > b.min_dwell.lower)
      dwell_ = add(b.min_dwell.lower, b.min_dwell.upper, 0.2);
    if (speed_limit.size() == n) ramp_speed_ = add(kRampSpeedScale.lower, kRampSpeedScale.upper, 0.15);
  }

  int size() const { return static_cast<int>(lower_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  std::vector<double> steps() const {
    std::vector<double> s(step_);
    for (int k = 0; k < size(); ++k) s[k] = std::min(s[k], 0.5 * (upper_[k] - lower_[k]));
    return s;
  }

  std::vector<double> encode(const Candidate& c) const {
    std::vector<double> z(size());
    for (int i = 0; i < n_; ++i) z[i] = std::log(c.kp_over_beta[i]), z[n_ + i] = std::log(c.kd[i]);
    if (period_ >= 0) z[period_] = std::log(c.trigger.period);
    if (ramp_ >= 0) z[ramp_] = c.ramp;
    if (threshold_ >= 0) z[threshold_] = std::log(c.trigger.threshold);
    if (dwell_ >= 0) z[dwell_] = c.trigger.min_dwell;
    if (ramp_speed_ >= 0)
      z[ramp_speed_] = c.ramp_speed.size() == n_ ? (c.ramp_speed.array() / speed_limit_.array()).maxCoeff() : 1.0;
    for (int k = 0; k < size(); ++k) z[k] = std::clamp(z[k], lower_[k], upper_[k]);
    return z;
  }

  Candidate decode(const double* z, const Candidate& defaults) const {
    Candidate c = defaults;
    c.kp_over_beta.resize(n_);
    c.kd.resize(n_);
    for (int i = 0; i < n_; ++i) c.kp_over_beta[i] = std::exp(z[i]), c.kd[i] = std::exp(z[n_ + i]);
    c.trigger.kind = trigger_;
    c.trigger.period = period_ >= 0 ? std::exp(z[period_]) : std::clamp(c.trigger.period, b_.period.lower, b_.period.upper);
    c.ramp = ramp_ >= 0 ? z[ramp_] : b_.ramp.lower;
    c.trigger.threshold = threshold_ >= 0 ? std::exp(z[threshold_])
                                          : std::clamp(c.trigger.threshold, b_.threshold.lower, b_.threshold.upper);
    c.trigger.min_dwell = dwell_ >= 0 ? z[dwell_] : std::clamp(c.trigger.min_dwell, b_.min_dwell.lower, b_.min_dwell.upper);
    if (ramp_speed_ >= 0) c.ramp_speed = z[ramp_speed_] * speed_limit_;
    return admit(c);
  }

  /// The admissible candidate of c (Stage2Options::admit), c itself without a rule.
  Candidate admit(const Candidate& c) const { return admit_ ? admit_(c) : c; }

 private:
  int add(double lo, double hi, double step) {
    lower_.push_back(lo);
    upper_.push_back(hi);
    step_.push_back(step);
    return size() - 1;
  }
  int n_;
  SearchBounds b_;
  UpdateTrigger::Kind trigger_;
  Eigen::VectorXd speed_limit_;
  std::function<Candidate(const Candidate&)> admit_;
  int period_ = -1, ramp_ = -1, threshold_ = -1, dwell_ = -1, ramp_speed_ = -1;
  std::vector<double> lower_, upper_, step_;
};

// One driver: its NLopt runs, its incumbent, its budget.
// A driver stopped by a time guard says "time budget (CPU-time guard)" or "(wall-time guard)".
constexpr const char* kTimeBudget = "time budget";

struct Driver {
  const TuningCases& cases;
  const Stage2Options& options;
  const Encoding& encoding;
  const Candidate& defaults;
  const CaseRunner& runner;
  Clock::time_point deadline;
  double cpu_deadline;
  std::mutex& progress_mutex;
  Stage2Driver report;
  double best = kInf;
  std::vector<double> best_z;
  Stage2Score best_score;
  long budget = 0;  // evaluations left
  double work_budget = kInf;  // work this driver may spend (Stage2Options::work_budget)
  const char* guard = "";  // the time guard that stopped it, if one did

  double horizon(const Candidate& c) const {
    const double window = settleWindow(c.trigger, true);
    const double cap = options.run.max_horizon;
    if (!std::isfinite(best)) return cap;
    // Long enough to see an improvement converge with its whole window, and half again as long
    // to rank the candidates that come close.
    return std::clamp(1.5 * best + window + 1.0, 3.0 * window, cap);
  }

  double evaluate(const double* z) {
    if (budget <= 0 || cancelled() || report.work >= work_budget) throw nlopt::forced_stop();
    // Which guard ended the search is part of the result (tune.json: stages.nlopt.drivers[].stop).
    if (processCpuSeconds() > cpu_deadline) guard = "CPU-time guard", throw nlopt::forced_stop();
    if (Clock::now() > deadline) guard = "wall-time guard", throw nlopt::forced_stop();
    --budget;
    ++report.evaluations;
    const Candidate c = encoding.decode(z, defaults);
    // A candidate whose worst t_c comes later than the incumbent's cannot beat it: its runs end
    // once they are outside the band a settle window past that (the window keeps the near
    // misses ranked by their remaining error).
    RunSettings run = options.run;
    if (std::isfinite(best) && best_score.converged && best_score.within_limit)
      run.converge_by = best + settleWindow(c.trigger, true);
    const Stage2Score s = scoreCandidate(cases, c, run, horizon(c), false, runner);
    report.work += s.work;
    if (s.value < best) {
      best = s.value;
      best_z.assign(z, z + encoding.size());
      best_score = s;
      if (options.progress && options.on_progress) {
        std::ostringstream line;
        line << "tune: stage 2 [" << report.algorithm << "] evaluation " << report.evaluations << ": score "
             << s.value << (s.converged ? " s (all converged" : " (not all converged")
             << (s.within_limit ? ")" : ", a peak above its limit)");
        std::lock_guard lock(progress_mutex);
        options.on_progress(line.str());
      }
    }
    return s.value;
  }

  bool cancelled() const { return options.run.cancel && options.run.cancel->load(); }

  static double callback(unsigned, const double* z, double*, void* data) {
    return static_cast<Driver*>(data)->evaluate(z);
  }

  // One NLopt run from z with `evaluations` more; Subplex is restarted from its best point
  // while a restart still improves it by more than 1e-3 s and budget remains.
  void run(nlopt::algorithm algorithm, std::vector<double> z, long evaluations) {
    budget = evaluations;
    for (int attempt = 0; attempt < 4 && budget > 0; ++attempt) {
      const double before = best;
      nlopt::opt opt(algorithm, encoding.size());
      opt.set_lower_bounds(encoding.lower());
      opt.set_upper_bounds(encoding.upper());
      opt.set_min_objective(&Driver::callback, this);
      opt.set_maxeval(static_cast<int>(budget) + 1);
      opt.set_xtol_abs(1e-3);
      opt.set_ftol_abs(1e-3);
      if (algorithm == nlopt::LN_SBPLX) opt.set_initial_step(encoding.steps());
      double value = 0.0;
      try {
        const nlopt::result r = opt.optimize(z, value);
        report.stop = r == nlopt::MAXEVAL_REACHED ? "evaluation budget"
                      : r == nlopt::XTOL_REACHED  ? "step tolerance"
                      : r == nlopt::FTOL_REACHED  ? "value tolerance"
                                                  : "nlopt result " + std::to_string(static_cast<int>(r));
      } catch (const nlopt::forced_stop&) {
        report.stop = cancelled()                   ? "interrupted"
                      : budget <= 0                 ? "evaluation budget"
                      : report.work >= work_budget ? "work budget"
                                                    : std::string(kTimeBudget) + " (" + guard + ")";
        return;
      } catch (const std::exception& e) {
        report.stop = std::string("nlopt: ") + e.what();
      }
      if (algorithm != nlopt::LN_SBPLX || !(best < before - 1e-3)) return;
      z = best_z;
      report.stop += ", restarted";
    }
  }
};

}  // namespace

namespace {

// The score of one candidate from its scenario outcomes (see the header).
Stage2Score scoreOutcomes(const std::vector<ScenarioOutcome>& outcomes, const Candidate& candidate,
                          const RunSettings& run) {
  const double window = settleWindow(candidate.trigger, true);
  Stage2Score score;
  score.converged = true;
  double worst = 0.0, excess = 0.0;
  for (const auto& o : outcomes) {
    score.horizon = std::max(score.horizon, o.horizon);
    double value;
    if (o.converged) {
      value = *o.convergence_time;
    } else if (o.diverged || !o.stop_reason.empty()) {  // blew up, or too stiff to be worth simulating
      value = 10.0 * run.max_horizon;
    } else {
      const double error = std::max(o.final_error, o.last_update_error);
      value = o.horizon + window * (1.0 + std::log10(1.0 + error / run.tolerance));
    }
    score.converged = score.converged && o.converged;
    const double n = static_cast<double>(o.scenario.q0.size());
    score.work += static_cast<double>(o.steps) * n * n;
    worst = std::max(worst, value);
    excess = std::max(excess, o.limit_excess);
  }
  score.within_limit = !(excess > 1e-9);
  score.value = worst;
  // Above every feasible score (≤ 10 max_horizon), growing with the excess so the search sees a slope.
  if (!score.within_limit) score.value += 2.0 * run.max_horizon * (1.0 + 10.0 * excess);
  if (score.converged) score.worst_time = worst;
  return score;
}

// A candidate whose sampled loop is beyond its margin (TuningCases::sampled_excess): infeasible,
// above every simulated score (≤ 10 max_horizon, + the limit penalty), with a slope towards the
// margin. value 0: within the margin, to be simulated.
Stage2Score sampledGateScore(const TuningCases& cases, const Candidate& candidate, const RunSettings& run) {
  Stage2Score score;
  const double excess = cases.sampled_excess ? cases.sampled_excess(candidate) : 0.0;
  if (excess > 0.0) {
    score.within_limit = false;
    score.value = 14.0 * run.max_horizon * (1.0 + std::min(excess, 1e6));
  }
  return score;
}

}  // namespace

std::vector<Stage2Score> scoreCandidates(const TuningCases& cases, const std::vector<Candidate>& candidates, const RunSettings& run,
                                         double horizon, const CaseRunner& runner, double cpu_deadline) {
  RunSettings settings = run;
  settings.adaptive = false;
  settings.min_horizon = settings.max_horizon = horizon;
  const std::size_t m = cases.size();
  std::vector<CaseJob> jobs;
  jobs.reserve(candidates.size() * m);
  std::vector<Stage2Score> gated;
  for (const Candidate& c : candidates) {
    gated.push_back(sampledGateScore(cases, c, run));
    if (gated.back().value > 0.0) continue;
    const std::vector<CaseJob> each = caseJobs(cases, loopGains(c), settings);
    jobs.insert(jobs.end(), each.begin(), each.end());
  }
  const std::vector<std::optional<ScenarioOutcome>> ran =
      runner.run(jobs, [cpu_deadline] { return processCpuSeconds() > cpu_deadline; });
  std::vector<ScenarioOutcome> outcomes(ran.size());
  std::vector<char> skipped(ran.size(), 0);
  for (std::size_t k = 0; k < ran.size(); ++k) ran[k] ? void(outcomes[k] = *ran[k]) : void(skipped[k] = 1);
  std::size_t first = 0;  // the first outcome of the next simulated candidate
  std::vector<Stage2Score> scores;
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (!gated[c].complete || gated[c].value > 0.0) {  // beyond the sampled loop's margin: not simulated
      scores.push_back(gated[c]);
      continue;
    }
    const std::size_t begin = first;
    first += m;
    if (std::any_of(skipped.begin() + begin, skipped.begin() + begin + m, [](char s) { return s != 0; })) {
      Stage2Score incomplete;
      incomplete.value = kInf;
      incomplete.complete = false;
      scores.push_back(incomplete);
      continue;
    }
    scores.push_back(scoreOutcomes({outcomes.begin() + begin, outcomes.begin() + begin + m}, candidates[c], run));
  }
  return scores;
}

Stage2Score scoreCandidate(const TuningCases& cases, const Candidate& candidate, const RunSettings& run,
                           double horizon, bool adaptive, const CaseRunner& runner) {
  if (!adaptive) return scoreCandidates(cases, {candidate}, run, horizon, runner).front();
  if (const Stage2Score gated = sampledGateScore(cases, candidate, run); gated.value > 0.0) return gated;
  RunSettings settings = run;
  settings.min_horizon = std::min(run.min_horizon, horizon);
  return scoreOutcomes(runner.runAll(caseJobs(cases, loopGains(candidate), settings)), candidate, run);
}

nlohmann::json Stage2Driver::toJson() const {
  return {{"algorithm", algorithm}, {"evaluations", evaluations}, {"work", work}, {"best", best}, {"stop", stop},
          {"seconds", seconds}};
}

nlohmann::json Stage2Result::toJson() const {
  nlohmann::json j = {{"method", "NLopt derivative-free on the simulated worst-case convergence time"},
                      {"score", score.value},
                      {"converged", score.converged},
                      {"within_limits", score.within_limit},
                      {"worst_time", score.worst_time ? nlohmann::json(*score.worst_time) : nlohmann::json()},
                      {"start_score", start_score.value},
                      {"alternative_scores", [&] {
                         nlohmann::json a = nlohmann::json::array();
                         for (const Stage2Score& score : alternative_scores) a.push_back(score.value);
                         return a;
                       }()},
                      {"scanned", scanned},
                      {"global_used", global_used},
                      {"evaluations", evaluations},
                      {"work", work},
                      {"seconds", seconds}};
  j["drivers"] = nlohmann::json::array();
  for (const auto& d : drivers) j["drivers"].push_back(d.toJson());
  return j;
}

namespace {

// The T × S scan's candidates, row by row. Row 0 holds each gain set (stage 1's, then the
// alternatives) at its own T and S; row r > 0 one period with every ramp, for every gain set.
struct ScanGrid {
  std::vector<Candidate> families;
  std::vector<std::vector<Candidate>> rows;
  std::vector<std::vector<std::size_t>> row_families;  // which gain set each candidate of a row varies
};

ScanGrid scanGrid(const Candidate& start, const Encoding& encoding, const Stage2Options& options, std::size_t scenarios) {
  ScanGrid g;
  g.families.push_back(start);
  for (const Candidate& alternative : options.alternatives)
    g.families.push_back(encoding.decode(encoding.encode(alternative).data(), alternative));  // into the box
  g.rows.push_back(g.families);
  g.row_families.emplace_back();
  for (std::size_t f = 0; f < g.families.size(); ++f) g.row_families[0].push_back(f);
  std::vector<double> periods{start.trigger.period}, ramps{start.ramp};
  const Range& T = options.bounds.period;
  // At most ~scan_runs simulations per gain set: with many scenarios the grid thins out evenly.
  int scan_periods = options.scan_periods, scan_ramps = options.scan_ramps;
  const double runs = static_cast<double>(scan_periods) * scan_ramps * scenarios;
  if (runs > options.scan_runs) {
    const double f = std::sqrt(options.scan_runs / runs);
    scan_periods = std::max(3, static_cast<int>(std::lround(scan_periods * f)));
    scan_ramps = std::max(2, static_cast<int>(std::lround(scan_ramps * f)));
  }
  if (options.trigger != UpdateTrigger::Kind::velocity)
    for (int k = 0; k < scan_periods && T.upper > T.lower; ++k)
      periods.push_back(T.lower * std::pow(T.upper / T.lower, k / std::max(1.0, scan_periods - 1.0)));
  if (options.bounds.ramp.upper > options.bounds.ramp.lower) {
    int taken = 0;
    for (double s : kScanRamps)
      if (options.bounds.ramp.contains(s) && taken++ < scan_ramps) ramps.push_back(s);
  }
  // Admitted points can coincide (every period below a dwell bound becomes the bound): each
  // (gain set, T, S) is scanned once.
  std::vector<std::tuple<std::size_t, double, double>> seen;
  for (std::size_t f = 0; f < g.families.size(); ++f) seen.emplace_back(f, g.families[f].trigger.period, g.families[f].ramp);
  for (double period : periods) {
    std::vector<Candidate> row;
    std::vector<std::size_t> of;
    for (std::size_t f = 0; f < g.families.size(); ++f)
      for (double ramp : ramps) {
        Candidate c = g.families[f];
        c.trigger.period = period;
        c.ramp = ramp;
        c = encoding.admit(c);
        const std::tuple<std::size_t, double, double> key{f, c.trigger.period, c.ramp};
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) continue;
        seen.push_back(key);
        row.push_back(c), of.push_back(f);
      }
    if (!row.empty()) g.rows.push_back(std::move(row)), g.row_families.push_back(std::move(of));
  }
  return g;
}

// The scanned candidates with their scores, in scan order.
struct ScanResult {
  double work = 0.0;  // integrator steps × N² of the rows run
  std::vector<Candidate> grid;
  std::vector<std::size_t> family_of;  // which gain set each scanned candidate varies
  std::vector<Stage2Score> scores;
};

// The scan only ranks: what matters is the order of the candidates that come near the best.
// So it goes row by row, and a run whose t_c would be later than kScanCutoff × the best
// converged worst case so far + 1 s ends there (converge_by: the candidates that beat the
// cut-off are simulated exactly as without it). Rows are whole batches, so the result does not
// depend on the thread count. CPU guard: the scan may take scan_cpu_share of the stage's
// budget; past it no run starts, and the candidates not finished are dropped (a row of long,
// torque-limited runs could otherwise eat the drivers' share too).
ScanResult runScan(const TuningCases& cases, const ScanGrid& g,
                   const Stage2Options& options, double horizon, const CaseRunner& runner) {
  ScanResult scan;
  const double scan_cpu_deadline = processCpuSeconds() + options.scan_cpu_share * options.max_cpu_seconds;
  const double scan_work = options.scan_cpu_share * options.work_budget;
  RunSettings scan_run = options.run;
  bool complete = true;
  for (std::size_t r = 0; r < g.rows.size() && complete; ++r) {
    double best = kInf;
    for (const Stage2Score& score : scan.scores)
      if (score.converged && score.within_limit) best = std::min(best, score.value);
    scan_run.converge_by = std::isfinite(best) ? kScanCutoff * best + 1.0 : kInf;
    // Row 0 (the starts) always runs whole; a later row stops at the deadline, the candidates
    // it did not finish are dropped.
    const std::vector<Stage2Score> scores =
        scoreCandidates(cases, g.rows[r], scan_run, horizon, runner, r == 0 ? kInf : scan_cpu_deadline);
    for (std::size_t k = 0; k < scores.size() && (complete = scores[k].complete); ++k) {
      scan.work += scores[k].work;
      scan.scores.push_back(scores[k]);
      scan.grid.push_back(g.rows[r][k]);
      scan.family_of.push_back(g.row_families[r][k]);
    }
    // Rows are whole batches, so the work budget ends the scan at the same row on every machine.
    complete = complete && scan.work < scan_work && processCpuSeconds() <= scan_cpu_deadline &&
               !(options.run.cancel && options.run.cancel->load());
  }
  return scan;
}

// Starts for the local searches: the scan's ranking, one per (T, ramp) basin (indices into the
// scan, best first).
std::vector<std::size_t> basinStarts(const ScanResult& scan, const std::vector<std::size_t>& order,
                                     const Stage2Options& options) {
  std::vector<std::size_t> basins;
  for (std::size_t k : order) {
    bool near = false;
    for (std::size_t j : basins)
      near = near || (scan.family_of[k] == scan.family_of[j] &&
                      std::abs(std::log(scan.grid[k].trigger.period / scan.grid[j].trigger.period)) < kBasinLogPeriod &&
                      std::abs(scan.grid[k].ramp - scan.grid[j].ramp) < kBasinRamp);
    if (!near && scan.scores[k].value < 10.0 * options.run.max_horizon) basins.push_back(k);
  }
  if (basins.empty()) basins.push_back(order.front());
  return basins;
}

}  // namespace

Stage2Result runStage2(const TuningCases& cases, const Candidate& start_candidate, const Stage2Options& options,
                       const CaseRunner& runner) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.max_seconds));
  const double cpu_deadline = processCpuSeconds() + options.max_cpu_seconds;
  const int n = static_cast<int>(start_candidate.kd.size());
  const Encoding encoding(n, options.bounds, options.trigger, options.run.limits.speed, options.admit);
  Stage2Result result;
  const Candidate start = encoding.decode(encoding.encode(start_candidate).data(), start_candidate);

  // Step 1: the T × S scan of every gain set, all at one horizon long enough for the prediction to show.
  const ScanGrid grid_rows = scanGrid(start, encoding, options, cases.size());
  const double longest_window = settleWindow(
      [&] { UpdateTrigger t = start.trigger; t.period = options.bounds.period.upper; return t; }(), true);
  const double scan_horizon =
      std::clamp(2.5 * options.predicted_time + longest_window, std::min(15.0, options.run.max_horizon),
                 options.run.max_horizon);
  const ScanResult scan = runScan(cases, grid_rows, options, scan_horizon, runner);
  const std::vector<Candidate>& grid = scan.grid;
  const std::vector<Stage2Score>& scanned = scan.scores;
  result.scanned = static_cast<long>(grid.size());
  result.start_score = scanned.front();
  for (std::size_t f = 1; f < grid_rows.families.size() && f < scanned.size(); ++f)
    result.alternative_scores.push_back(scanned[f]);

  // Step 2: the drivers' starts.
  std::vector<std::size_t> order(grid.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return scanned[a].value < scanned[b].value; });
  const std::size_t first = order.front();
  std::size_t second = order.size() > 1 ? order[1] : first;
  for (std::size_t k : order)  // the best of another T basin
    if (std::abs(std::log(grid[k].trigger.period / grid[first].trigger.period)) > kBasinLogPeriod) {
      second = k;
      break;
    }
  const bool misled = !scanned[first].converged;
  // Basins dealt alternately to A and B, so that budget left after a search settles goes to the
  // next basin.
  const std::vector<std::size_t> basins = basinStarts(scan, order, options);
  std::vector<std::size_t> starts_a, starts_b;
  for (std::size_t k = 0; k < basins.size(); ++k) (k % 2 == 0 ? starts_a : starts_b).push_back(basins[k]);
  // B goes global where the surrogate misleads, and where the scan found a single basin (a
  // second local search from the same point would repeat A).
  result.global_used = options.global && (misled || starts_b.empty());
  if (starts_b.empty()) starts_b.push_back(second);

  if (options.progress && options.on_progress) {
    std::ostringstream line;
    line << "tune: stage 2 scan of " << grid.size() << " (T, ramp) pairs at " << scan_horizon
         << " s: stage 1's point scores " << scanned.front().value
         << (result.alternative_scores.empty() ? std::string()
                                               : ", the first alternative " + std::to_string(result.alternative_scores.front().value))
         << ", best " << scanned[first].value << " (T " << grid[first].trigger.period << " s, ramp " << grid[first].ramp
         << " s)" << (misled ? "; no point converges everywhere: the surrogate misleads" : "")
         << (result.global_used ? "; driver B searches globally" : "");
    options.on_progress(line.str());
  }

  // Step 3: the two drivers, side by side.
  std::mutex progress_mutex;
  auto make = [&](const char* name, std::size_t from) {
    Driver d{cases, options, encoding, grid[from], runner, deadline, cpu_deadline, progress_mutex, {}, kInf, {}, {}, 0};
    d.report.algorithm = name;
    d.best = scanned[from].value;
    d.best_z = encoding.encode(grid[from]);
    d.best_score = scanned[from];
    return d;
  };
  Driver a = make("A: subplex", starts_a.front());
  Driver b = make(result.global_used ? "B: crs2+subplex" : "B: subplex", result.global_used ? first : starts_b.front());
  const double left = std::max(0.0, options.work_budget - scan.work);
  a.work_budget = options.global ? 0.5 * left : left;
  b.work_budget = 0.5 * left;
  // Breadth before depth: a Subplex search gets within ~1 % of where it ends in its first ~100
  // evaluations and spends the rest polishing, so each basin gets a third of the budget and what
  // is left polishes the best point found.
  auto local = [&](Driver& d, const std::vector<std::size_t>& starts, long evaluations) {
    const long end = d.report.evaluations + evaluations;
    const long per_start = std::max(1L, evaluations / 3);
    for (std::size_t k : starts) {
      if (d.report.evaluations >= end) break;
      d.run(nlopt::LN_SBPLX, encoding.encode(grid[k]), std::min(per_start, end - d.report.evaluations));
      if (d.report.stop.rfind(kTimeBudget, 0) == 0 || d.report.stop == "interrupted") return;
    }
    if (d.report.evaluations < end) {
      d.run(nlopt::LN_SBPLX, d.best_z, end - d.report.evaluations);
      d.report.stop += " (polish)";
    }
  };
  auto timed = [](Driver& d, auto body) {
    const auto t = Clock::now();
    body();
    d.report.seconds = std::chrono::duration<double>(Clock::now() - t).count();
    d.report.best = d.best;
  };
  std::thread a_thread([&] { timed(a, [&] { local(a, starts_a, options.evaluations); }); });
  if (options.global) {
    timed(b, [&] {
      if (result.global_used) {
        b.run(nlopt::GN_CRS2_LM, b.best_z, options.evaluations * 3 / 5);
        const std::string stop = b.report.stop;
        b.run(nlopt::LN_SBPLX, b.best_z, options.evaluations - b.report.evaluations);
        b.report.stop = "crs2: " + stop + "; subplex: " + b.report.stop;
      } else {
        local(b, starts_b, options.evaluations);
      }
    });
  }
  a_thread.join();

  const Driver& winner = (options.global && b.best < a.best) ? b : a;
  result.best = encoding.decode(winner.best_z.data(), start);
  result.score = winner.best_score;
  result.drivers.push_back(a.report);
  if (options.global) result.drivers.push_back(b.report);
  result.evaluations = result.scanned;
  result.work = scan.work;
  for (const auto& d : result.drivers) result.evaluations += d.evaluations, result.work += d.work;
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

Stage2Result continueStage2(const TuningCases& cases, const Stage2Result& before, const Stage2Options& options,
                            const std::string& label, const CaseRunner& runner) {
  Stage2Result after = runStage2(cases, before.best, options, runner);
  after.evaluations += before.evaluations;
  after.work += before.work;
  after.seconds += before.seconds;
  after.start_score = before.start_score;
  after.alternative_scores = before.alternative_scores;
  std::vector<Stage2Driver> drivers = before.drivers;
  for (Stage2Driver d : after.drivers) d.algorithm = label + d.algorithm, drivers.push_back(d);
  after.drivers = drivers;
  return after;
}

}  // namespace ejtune
