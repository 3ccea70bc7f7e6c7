#include "tuner/feasible_start.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/simulator.hpp"

namespace ejtune {

namespace {

// Rungs of the ladder: 8 rungs of ×1.5 on the ramp reach 17× the first ramp (0.3 s → 5 s, the
// longest sensible move) and ×0.85 on the ramp speed 0.32× where it started, near the low end of
// stage 2's ramp-speed range.
constexpr int kRungs = 8;
constexpr double kStretch = 1.5;
constexpr double kSlowdown = 0.85;
// A step cannot be stretched: the ladder starts from a ramp of this length [s] (the shortest
// ramp of stage 2's scan beside 0).
constexpr double kFirstRamp = 0.3;

// The rung k of the ladder.
Candidate rung(const Candidate& c, int k, const SearchBounds& bounds) {
  if (k == 0) return c;
  Candidate s = c;
  const double ramp = std::min(bounds.ramp.upper, std::max(c.ramp, kFirstRamp) * std::pow(kStretch, k));
  s.ramp = std::max(c.ramp, ramp);
  s.trigger.period = std::clamp(c.trigger.period + (s.ramp - c.ramp), bounds.period.lower, bounds.period.upper);
  if (s.ramp_speed.size()) s.ramp_speed = c.ramp_speed * std::pow(kSlowdown, k);
  return s;
}

}  // namespace

StretchedStart stretchToLimits(const TuningCases& cases, const Candidate& candidate, const SearchBounds& bounds, const RunSettings& run,
                               const CaseRunner& runner) {
  std::vector<Candidate> ladder;
  for (int k = 0; k < kRungs; ++k) ladder.push_back(rung(candidate, k, bounds));
  const std::size_t m = cases.size();
  std::vector<CaseJob> jobs;
  for (std::size_t k = 0; k < ladder.size() * m; ++k) {
    const Candidate& c = ladder[k / m];
    const Scenario& scenario = cases.scenario(k % m);
    // Peaks only: a run needs its first two iterations, the first stretched to its move
    // (1.5 max_j |Δq_j|/V_j at ramp speed V), not convergence; a run that breaks a limit ends with
    // the iteration that broke it, one that converges once that is decided.
    double first_move = c.ramp;
    if (c.ramp_speed.size() == scenario.qd.size())
      first_move = std::max(first_move, 1.5 * ((scenario.qd - scenario.q0).cwiseAbs().array() / c.ramp_speed.array()).maxCoeff());
    RunSettings settings = run;
    settings.adaptive = false;
    settings.min_horizon = settings.max_horizon =
        std::min(run.max_horizon, 2.0 * c.trigger.period + (first_move - c.ramp) + settleWindow(c.trigger, true));
    settings.stop_on_limit = true;
    settings.stop_when_converged = true;
    jobs.push_back({&cases.plant(k % m), loopGains(c), scenario, settings});
  }
  std::vector<double> excess(jobs.size());
  const auto outcomes = runner.run(jobs);
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    // A run that blew up (or did not run) is as far from fitting as can be.
    excess[k] = !outcomes[k] || outcomes[k]->diverged ? std::numeric_limits<double>::infinity()
                                                      : std::max(0.0, outcomes[k]->limit_excess);
  }
  StretchedStart best;
  best.excess = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kRungs; ++k) {
    const double worst = *std::max_element(excess.begin() + k * m, excess.begin() + (k + 1) * m);
    if (worst <= 1e-9) return {ladder[k], k, true, worst};
    if (worst < best.excess) best = {ladder[k], k, false, worst};
  }
  return best;
}

}  // namespace ejtune
