#include "reports/region_horizon.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analysis/simulator.hpp"

namespace ejtune {
namespace {

// The spacing of updates: the period, or for the velocity trigger the shortest dwell.
double updateSpacing(const UpdateTrigger& trigger) {
  return trigger.kind == UpdateTrigger::Kind::velocity ? std::max(trigger.min_dwell, 0.1) : trigger.period;
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g s", s);
  return buf;
}

}  // namespace

double defaultRegionHorizon(const UpdateTrigger& trigger) {
  return std::max(kRegionShortestHorizon,
                  kRegionExpectedIterations * updateSpacing(trigger) + settleWindow(trigger, true));
}

int updatesBeforeConvergence(double horizon, const UpdateTrigger& trigger) {
  const double room = horizon - settleWindow(trigger, true);
  if (room < 0) return -1;  // not even t_c = 0 could be counted
  return static_cast<int>(std::floor(room / updateSpacing(trigger) + 1e-9));
}

std::optional<std::string> horizonWarning(double horizon, const UpdateTrigger& trigger) {
  const int updates = updatesBeforeConvergence(horizon, trigger);
  if (updates >= kRegionFewestIterations) return std::nullopt;
  const double settle = settleWindow(trigger, true);
  std::string text = "the horizon of " + seconds(horizon) + " must reach " + seconds(settle) +
                     " (two update periods, SPEC §2) past the convergence time, which leaves ";
  text += updates < 0 ? "no time at all" : std::to_string(updates) + " update" + (updates == 1 ? "" : "s");
  text += " before it: the iterative scheme can (almost) never be called converged here, so the simulated "
          "region is empty or nearly so whatever the gains. Give --duration " +
          seconds(defaultRegionHorizon(trigger)) + " or more.";
  return text;
}

}  // namespace ejtune
