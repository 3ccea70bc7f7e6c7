// SimulationOptions::problem: the rules the command line's simulate flags are checked by.
#include <cmath>

#include "analysis/simulator.hpp"
#include "model/sampling_rules.hpp"

namespace ejtune {

namespace {

bool allPositive(const Eigen::VectorXd& v) {
  for (int i = 0; i < v.size(); ++i)
    if (!(v[i] > 0)) return false;
  return true;
}

}  // namespace

std::optional<OptionProblem> SimulationOptions::problem() const {
  if (!(duration > 0)) return OptionProblem{"duration", "duration", "must be positive"};
  if (!(tolerance > 0)) return OptionProblem{"tolerance", "tol", "must be positive"};
  // Odeint's error control divides by atol + rtol·|x|: a zero atol rejects every step at a state
  // component that is zero (the resting velocities), a negative one accepts garbage.
  if (!(relative_tolerance > 0)) return OptionProblem{"relative_tolerance", "rtol", "must be positive"};
  if (!(absolute_tolerance > 0)) return OptionProblem{"absolute_tolerance", "atol", "must be positive"};
  if (!allPositive(torque_limit)) return OptionProblem{"torque_limit", "torque-limit", "every entry must be positive"};
  if (!allPositive(speed_limit)) return OptionProblem{"speed_limit", "speed-limit", "every entry must be positive"};
  if (!allPositive(spring_torque_limit))
    return OptionProblem{"spring_torque_limit", "spring-torque-limit", "every entry must be positive"};
  if (!(max_seconds > 0)) return OptionProblem{"max_seconds", "max-seconds", "must be positive"};
  if (!(max_steps >= 1) || max_steps > 1'000'000'000'000L)
    return OptionProblem{"max_steps", "max-steps", "must be in [1, 1e12]"};
  if (!(max_step > 0)) return OptionProblem{"max_step", "max-step", "must be positive"};
  if (max_series_points < 2) return OptionProblem{"max_series_points", "max-series-points", "must be at least 2"};
  if (!(tail_window >= 0) || !std::isfinite(tail_window))
    return OptionProblem{"tail_window", "tail-window", "must be non-negative and finite"};
  if (auto problem = samplingProblem(sampling)) {
    problem->member = "sampling." + problem->member;
    return problem;
  }
  return std::nullopt;
}

}  // namespace ejtune
