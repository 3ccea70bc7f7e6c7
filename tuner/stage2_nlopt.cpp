#include "tuner/stage2_nlopt.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <mutex>
#include <thread>

#include "analysis/simulator.hpp"

namespace ejtune {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();

// z ↔ candidate.
class Encoding {
 public:
  Encoding(int n, const SearchBounds& b, UpdateTrigger::Kind trigger) : n_(n), b_(b), trigger_(trigger) {
    for (int i = 0; i < n; ++i) add(std::log(b.kp_over_beta->lower), std::log(b.kp_over_beta->upper), 0.3);
    for (int i = 0; i < n; ++i) add(std::log(b.kd->lower), std::log(b.kd->upper), 0.3);
    if (trigger != UpdateTrigger::Kind::velocity) period_ = add(std::log(b.period.lower), std::log(b.period.upper), 0.15);
    if (b.ramp.upper > b.ramp.lower) ramp_ = add(b.ramp.lower, b.ramp.upper, 0.3);
    if (trigger != UpdateTrigger::Kind::timer) {
      threshold_ = add(std::log(b.threshold.lower), std::log(b.threshold.upper), 0.5);
      dwell_ = add(b.min_dwell.lower, b.min_dwell.upper, 0.2);
    }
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
    if (threshold_ >= 0) z[threshold_] = std::log(c.trigger.threshold), z[dwell_] = c.trigger.min_dwell;
    for (int k = 0; k < size(); ++k) z[k] = std::clamp(z[k], lower_[k], upper_[k]);
    return z;
  }

  Candidate decode(const double* z, const Candidate& defaults) const {
    Candidate c = defaults;
    c.kp_over_beta.resize(n_);
    c.kd.resize(n_);
    for (int i = 0; i < n_; ++i) c.kp_over_beta[i] = std::exp(z[i]), c.kd[i] = std::exp(z[n_ + i]);
    c.trigger.kind = trigger_;
    if (period_ >= 0) c.trigger.period = std::exp(z[period_]);
    c.ramp = ramp_ >= 0 ? z[ramp_] : b_.ramp.lower;
    if (threshold_ >= 0) c.trigger.threshold = std::exp(z[threshold_]), c.trigger.min_dwell = z[dwell_];
    return c;
  }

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
  int period_ = -1, ramp_ = -1, threshold_ = -1, dwell_ = -1;
  std::vector<double> lower_, upper_, step_;
};

// One driver: its NLopt runs, its incumbent, its budget.
struct Driver {
  const ElasticJointPlant& plant;
  const std::vector<Scenario>& scenarios;
  const Stage2Options& options;
  const Encoding& encoding;
  const Candidate& defaults;
  ThreadPool& pool;
  Clock::time_point deadline;
  std::mutex& progress_mutex;
  Stage2Driver report;
  double best = kInf;
  std::vector<double> best_z;
  Stage2Score best_score;
  long budget = 0;  // evaluations left

  double horizon(const Candidate& c) const {
    const double window = settleWindow(c.trigger, true);
    const double cap = options.run.max_horizon;
    if (!std::isfinite(best)) return cap;
    // Long enough to see an improvement converge with its whole window, and half again as long
    // to rank the candidates that come close.
    return std::clamp(1.5 * best + window + 1.0, 3.0 * window, cap);
  }

  double evaluate(const double* z) {
    if (budget <= 0 || Clock::now() > deadline) throw nlopt::forced_stop();
    --budget;
    ++report.evaluations;
    const Candidate c = encoding.decode(z, defaults);
    const Stage2Score s = scoreCandidate(plant, scenarios, c, options.run, horizon(c), false, pool);
    if (s.value < best) {
      best = s.value;
      best_z.assign(z, z + encoding.size());
      best_score = s;
      if (options.progress) {
        std::lock_guard lock(progress_mutex);
        std::cerr << "tune: stage 2 [" << report.algorithm << "] evaluation " << report.evaluations << ": score "
                  << s.value << (s.converged ? " s (all converged" : " (not all converged")
                  << (s.within_limit ? ")" : ", torque above the limit)") << "\n";
      }
    }
    return s.value;
  }

  static double callback(unsigned, const double* z, double*, void* data) {
    return static_cast<Driver*>(data)->evaluate(z);
  }

  void run(nlopt::algorithm algorithm, std::vector<double> z, long evaluations) {
    nlopt::opt opt(algorithm, encoding.size());
    opt.set_lower_bounds(encoding.lower());
    opt.set_upper_bounds(encoding.upper());
    opt.set_min_objective(&Driver::callback, this);
    opt.set_maxeval(static_cast<int>(evaluations) + 1);
    opt.set_xtol_abs(1e-3);
    opt.set_ftol_abs(1e-3);
    if (algorithm == nlopt::LN_SBPLX) opt.set_initial_step(encoding.steps());
    budget = evaluations;
    double value = 0.0;
    try {
      const nlopt::result r = opt.optimize(z, value);
      report.stop = r == nlopt::MAXEVAL_REACHED ? "evaluation budget"
                    : r == nlopt::XTOL_REACHED  ? "step tolerance"
                    : r == nlopt::FTOL_REACHED  ? "value tolerance"
                                                : "nlopt result " + std::to_string(static_cast<int>(r));
    } catch (const nlopt::forced_stop&) {
      report.stop = budget <= 0 ? "evaluation budget" : "time budget";
    } catch (const std::exception& e) {
      report.stop = std::string("nlopt: ") + e.what();
    }
  }
};

}  // namespace

Stage2Score scoreCandidate(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios,
                           const Candidate& candidate, const RunSettings& run, double horizon,
                           bool adaptive, ThreadPool& pool) {
  GainSet set;
  set.gains = {candidate.kp_over_beta, candidate.kd, 1.0};  // the loop sees K_P/β only
  set.trigger = candidate.trigger;
  set.ramp = candidate.ramp;
  RunSettings settings = run;
  settings.adaptive = adaptive;
  settings.min_horizon = adaptive ? std::min(run.min_horizon, horizon) : horizon;
  settings.max_horizon = adaptive ? run.max_horizon : horizon;
  std::vector<ScenarioOutcome> outcomes(scenarios.size());
  pool.parallelFor(scenarios.size(), [&](std::size_t k) { outcomes[k] = runScenario(plant, set, scenarios[k], settings); });

  const double window = settleWindow(candidate.trigger, true);
  Stage2Score score;
  score.converged = true;
  double worst = 0.0, excess = 0.0;
  for (const auto& o : outcomes) {
    score.horizon = std::max(score.horizon, o.horizon);
    double value;
    if (o.converged) {
      value = *o.convergence_time;
    } else if (o.diverged) {
      value = 10.0 * run.max_horizon;
    } else {
      const double error = std::max(o.final_error, o.last_update_error);
      value = o.horizon + window * (1.0 + std::log10(1.0 + error / run.tolerance));
    }
    score.converged = score.converged && o.converged;
    worst = std::max(worst, value);
    if (run.torque_limit.size() == o.peak_demanded_torque.size())
      excess = std::max(excess, (o.peak_demanded_torque.array() / run.torque_limit.array() - 1.0).maxCoeff());
  }
  score.within_limit = !(excess > 1e-9);
  score.value = worst;
  if (!score.within_limit) score.value += 2.0 * run.max_horizon * (1.0 + 10.0 * excess);
  if (score.converged) score.worst_time = worst;
  return score;
}

nlohmann::json Stage2Driver::toJson() const {
  return {{"algorithm", algorithm}, {"evaluations", evaluations}, {"best", best}, {"stop", stop}, {"seconds", seconds}};
}

nlohmann::json Stage2Result::toJson() const {
  nlohmann::json j = {{"method", "NLopt derivative-free on the simulated worst-case convergence time"},
                      {"score", score.value},
                      {"converged", score.converged},
                      {"within_torque_limit", score.within_limit},
                      {"worst_time", score.worst_time ? nlohmann::json(*score.worst_time) : nlohmann::json()},
                      {"start_ramp", start_ramp},
                      {"evaluations", evaluations},
                      {"seconds", seconds}};
  j["drivers"] = nlohmann::json::array();
  for (const auto& d : drivers) j["drivers"].push_back(d.toJson());
  return j;
}

Stage2Result runStage2(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios,
                       const Candidate& start_candidate, const Stage2Options& options, ThreadPool& pool) {
  const auto t0 = Clock::now();
  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.max_seconds));
  const int n = static_cast<int>(start_candidate.kd.size());
  const Encoding encoding(n, options.bounds, options.trigger);
  Stage2Result result;

  // The ramp first: stage 1 knows nothing of torque peaks, and the ramp is what brings them down.
  Candidate start = encoding.decode(encoding.encode(start_candidate).data(), start_candidate);
  Stage2Score start_score;
  start_score.value = kInf;
  {
    std::vector<double> ramps{start.ramp};
    if (options.bounds.ramp.upper > options.bounds.ramp.lower)
      for (double s : {0.0, 0.3, 0.6, 1.0, 1.5, 2.0, 2.5, 3.0})
        if (options.bounds.ramp.contains(s) && std::abs(s - start.ramp) > 1e-9) ramps.push_back(s);
    double best_time = kInf;
    for (double s : ramps) {
      Candidate c = start;
      c.ramp = s;
      const double window = settleWindow(c.trigger, true);
      const double horizon = std::isfinite(best_time) ? std::clamp(1.5 * best_time + window + 1.0, 3.0 * window,
                                                                  options.run.max_horizon)
                                                      : options.run.max_horizon;
      const Stage2Score score = scoreCandidate(plant, scenarios, c, options.run, horizon, false, pool);
      ++result.evaluations;
      if (score.value < start_score.value) {
        start_score = score;
        result.start_ramp = s;
        if (score.converged) best_time = *score.worst_time;
      }
    }
    start.ramp = result.start_ramp;
    if (options.progress)
      std::cerr << "tune: stage 2 start: ramp " << start.ramp << " s, score " << start_score.value << "\n";
  }

  std::mutex progress_mutex;
  auto make = [&](const char* name) {
    Driver d{plant, scenarios, options, encoding, start, pool, deadline, progress_mutex, {}, kInf, {}, {}, 0};
    d.report.algorithm = name;
    d.best = start_score.value;  // the scan's score: its horizon rule already applies
    d.best_z = encoding.encode(start);
    d.best_score = start_score;
    return d;
  };
  Driver local = make("subplex");
  Driver global = make("crs2+subplex");
  auto timed = [](Driver& d, auto body) {
    const auto t = Clock::now();
    body();
    d.report.seconds = std::chrono::duration<double>(Clock::now() - t).count();
    d.report.best = d.best;
  };
  std::thread local_thread([&] { timed(local, [&] { local.run(nlopt::LN_SBPLX, encoding.encode(start), options.evaluations); }); });
  if (options.global) {
    timed(global, [&] {
      const long global_part = options.evaluations * 3 / 5;
      global.run(nlopt::GN_CRS2_LM, encoding.encode(start), global_part);
      const std::string stop = global.report.stop;
      global.run(nlopt::LN_SBPLX, global.best_z, options.evaluations - global.report.evaluations);
      global.report.stop = "crs2: " + stop + "; subplex: " + global.report.stop;
    });
  }
  local_thread.join();

  const Driver& winner = (options.global && global.best < local.best) ? global : local;
  result.best = encoding.decode(winner.best_z.data(), start);
  result.score = winner.best_score;
  result.drivers.push_back(local.report);
  if (options.global) result.drivers.push_back(global.report);
  for (const auto& d : result.drivers) result.evaluations += d.evaluations;
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace ejtune
