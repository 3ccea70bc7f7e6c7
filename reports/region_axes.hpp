// The plane a region report scans (SPEC §6): two axes, each one parameter of the iterative
// scheme around a base point. Scales multiply the base vectors (K, K_P, K_D); β, γ and the timer
// period T replace the base value.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {

enum class RegionAxisName { stiffness_scale, kp_scale, kd_scale, beta, gamma, period };

struct RegionAxis {
  RegionAxisName name = RegionAxisName::stiffness_scale;
  double lo = 0.0, hi = 1.0;

  std::string key() const;    ///< the flag's NAME, e.g. "stiffness_scale"
  std::string label() const;  ///< for figures, e.g. "stiffness scale s (K = s K_0)"
  /// The value at lattice index i of a resolution-point axis (i = 0 → lo, i = resolution−1 → hi).
  double at(int i, int resolution) const { return lo + (hi - lo) * i / (resolution - 1); }
};

/// Parses NAME:LO:HI (LO, HI may be `pi` expressions). Throws InputError naming `flag`.
RegionAxis parseRegionAxis(const std::string& text, const std::string& flag);

/// Everything `simulate` takes, for the iterative scheme: the point the axes move away from.
struct RegionBase {
  Arm arm;                        ///< K_0 = the arm's stiffness (file or --stiffness)
  GainSet set;                    ///< K_P,0, K_D,0, β_0, γ (optional), trigger (T_0), ramp
  Eigen::VectorXd q_initial;      ///< q_0, at rest
  Eigen::VectorXd q_desired;      ///< q_d
  SimulationOptions simulation;   ///< horizon, tolerance, torque limit (trigger comes from set)
  DriveModel model = DriveModel::reduced;
};

/// The scheme's parameters at one point of the plane.
struct RegionSetting {
  Eigen::VectorXd stiffness;  ///< K
  GainSet set;                ///< K_P, K_D, β, γ, trigger
};

/// Applies x = xv and y = yv to the base point.
RegionSetting applyAxes(const RegionBase& base, const RegionAxis& x, double xv, const RegionAxis& y, double yv);

}  // namespace ejtune
