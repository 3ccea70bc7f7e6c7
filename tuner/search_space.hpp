// The decision variables of tuning and their bounds (SPEC §5): K_P, K_D (diagonal), β, γ, the
// update trigger (timer period T; for `either` also the velocity threshold and minimum dwell)
// and the reference ramp S. The closed loop depends on K_P and β only through K_P/β (SPEC §2),
// so the simulation-based stage searches K_P' = K_P/β and splits it afterwards (splitGains).
#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"

namespace ejtune {

struct Range {
  double lower = 0.0, upper = 0.0;
  bool contains(double v) const { return v >= lower && v <= upper; }
};

/// Bounds of the search. The per-joint K_P/β and K_D ranges come from the arm unless given
/// (resolveBounds): a motor loop much stiffer than its joint spring gains nothing but torque and
/// integration cost, and one much softer cannot hold the arm.
struct SearchBounds {
  std::optional<Range> kp_over_beta;  ///< K_P/β, every joint [Nm/rad]; default per joint [0.01 K_i, 4 K_i]
  std::optional<Range> kd;            ///< K_D, every joint [Nm s/rad]; default per joint [0.01, 100] √(K_i B_i)
  Eigen::VectorXd kp_lower, kp_upper; ///< resolved K_P/β bounds per joint
  Eigen::VectorXd kd_lower, kd_upper; ///< resolved K_D bounds per joint
  Range period{0.3, 6.0};             ///< T [s]
  Range ramp{0.0, 3.0};               ///< S [s]
  Range threshold{1e-3, 1.0};         ///< velocity threshold on ‖θ̇‖ [rad/s] (either, velocity)
  Range min_dwell{0.1, 3.0};          ///< minimum dwell [s] (either, velocity)
};

/// Fills the per-joint bounds from the ranges or from K and B, and checks every range (lower ≤
/// upper, positive where needed). Throws InputError naming the flag.
SearchBounds resolveBounds(const SearchBounds& given, const Eigen::VectorXd& stiffness,
                           const Eigen::VectorXd& rotor_inertia);

/// A candidate in the closed-loop coordinates the simulation sees.
struct Candidate {
  Eigen::VectorXd kp_over_beta;  ///< K_P' = K_P/β
  Eigen::VectorXd kd;
  UpdateTrigger trigger;
  double ramp = 0.0;
  Eigen::VectorXd ramp_speed;    ///< speed-limited ramp V_j (empty: none)
};

/// K_P and β from K_P': β = α (1 + margin)/min K_P' makes (b) hold with that margin and is the
/// smallest β that does (ρ_bound falls with β), K_P = β K_P'. γ is left to the conditions code
/// (the best γ for K). α must be positive.
GainSet splitGains(const Candidate& candidate, double alpha, double kp_margin);

/// The candidate of a gain set: K_P' = K_P/β.
Candidate candidateOf(const GainSet& set);

/// The gain set a simulation of the candidate runs: K_P = K_P', β = 1 (the closed loop sees
/// K_P/β only), with its trigger, ramp and ramp speed.
GainSet loopGains(const Candidate& candidate);

/// Parses "LO:HI" (pi expressions allowed). Throws InputError naming `flag`.
Range parseRange(const std::string& text, const std::string& flag);

}  // namespace ejtune
