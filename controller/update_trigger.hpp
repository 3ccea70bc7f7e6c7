// When an iteration of the learning scheme ends (SPEC §2).
#pragma once

#include <optional>
#include <string>

namespace ejtune {

/// The shortest timer period accepted [s]. An iteration of the learning scheme shorter than one
/// cycle of a servo loop (1 kHz) means nothing physically, and each period costs the simulator at
/// least one step: 1e-9 s over 12 s would be 1.2e10 steps.
inline constexpr double kShortestPeriod = 1e-3;

struct UpdateTrigger {
  enum class Kind { timer, velocity, either };
  Kind kind = Kind::timer;
  double period = 3.0;      ///< T [s]: timer and either (the seed used 3 s)
  double threshold = 1e-3;  ///< thr on ‖θ̇‖₂ [rad/s]: velocity and either
  double min_dwell = 0.5;   ///< [s] an iteration lasts at least this long (velocity and either)

  /// The velocity test, evaluated at the integrator's step ends.
  bool velocityFires(double time_in_iteration, double motor_speed) const {
    if (kind == Kind::timer) return false;
    return time_in_iteration >= min_dwell && motor_speed < threshold;
  }
  bool hasTimer() const { return kind != Kind::velocity; }
};

inline std::string toString(UpdateTrigger::Kind kind) {
  switch (kind) {
    case UpdateTrigger::Kind::timer: return "timer";
    case UpdateTrigger::Kind::velocity: return "velocity";
    case UpdateTrigger::Kind::either: return "either";
  }
  return "timer";
}

/// The one parser of a trigger's name ("timer", "velocity", "either"), for the command line, gains
/// files and Python alike; nothing for any other text.
inline std::optional<UpdateTrigger::Kind> triggerKindNamed(const std::string& name) {
  for (auto kind : {UpdateTrigger::Kind::timer, UpdateTrigger::Kind::velocity, UpdateTrigger::Kind::either})
    if (name == toString(kind)) return kind;
  return std::nullopt;
}
inline constexpr const char* kTriggerNames = "timer, velocity or either";

}  // namespace ejtune
