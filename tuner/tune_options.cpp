// TuneOptions::problem and VerificationOptions::problem: the rules the command line's tune and
// verify flags are checked by.
#include <cmath>

#include "tuner/tuner.hpp"
#include "tuner/verification.hpp"

namespace ejtune {

namespace {

std::optional<OptionProblem> limitsProblem(const ActuatorLimits& limits) {
  const auto positive = [](const Eigen::VectorXd& v) { return v.size() == 0 || (v.array() > 0).all(); };
  if (!positive(limits.torque)) return OptionProblem{"limits.torque", "torque-limit", "every entry must be positive"};
  if (!positive(limits.speed)) return OptionProblem{"limits.speed", "speed-limit", "every entry must be positive"};
  if (!positive(limits.spring_torque))
    return OptionProblem{"limits.spring_torque", "spring-torque-limit", "every entry must be positive"};
  return std::nullopt;
}

}  // namespace

std::optional<OptionProblem> TuneOptions::problem() const {
  if (!(tolerance > 0)) return OptionProblem{"tolerance", "tol", "must be positive"};
  if (auto p = limitsProblem(limits)) return p;
  if (alpha && (!(*alpha > 0) || !std::isfinite(*alpha)))
    return OptionProblem{"alpha", "alpha", "must be positive and finite"};
  if (stage2_evaluations < 1) return OptionProblem{"stage2_evaluations", "evaluations", "must be at least 1"};
  if (!(stage2_cpu_seconds > 0)) return OptionProblem{"stage2_cpu_seconds", "time-budget", "must be positive"};
  if (!(stage2_wall_seconds > 0)) return OptionProblem{"stage2_wall_seconds", "time-budget", "must be positive"};
  if (!(stage2_work > 0)) return OptionProblem{"stage2_work", "work-budget", "must be positive"};
  if (adversarial.rounds < 0) return OptionProblem{"adversarial.rounds", "rounds", "must be non-negative"};
  if (adversarial.probe_pairs < 1) return OptionProblem{"adversarial.probe_pairs", "probe-pairs", "must be at least 1"};
  if (!(max_horizon > 0)) return OptionProblem{"max_horizon", "max-horizon", "must be positive"};
  if (auto p = alpha_options.problem()) return p;
  return std::nullopt;
}

std::optional<OptionProblem> VerificationOptions::problem() const {
  if (!(run.tolerance > 0)) return OptionProblem{"run.tolerance", "tol", "must be positive"};
  if (auto p = limitsProblem(run.limits)) return OptionProblem{"run." + p->member, p->flag, p->message};
  if (!(run.max_horizon > 0)) return OptionProblem{"run.max_horizon", "duration", "must be positive"};
  return std::nullopt;
}

}  // namespace ejtune
