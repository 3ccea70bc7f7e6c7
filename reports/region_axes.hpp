// The plane a region report scans (SPEC §6): two axes, each one parameter of the iterative
// scheme around a base point. Scales multiply the base vectors (K, K_P, K_D); β, γ and the timer
// period T replace the base value. Two axes grow what the user does not know (SPEC §5
// "Uncertainty"): `payload` m [kg] makes the payload range [min(lo, m), m] (lo the base's lower
// end, 0 without one), `stiffness_tolerance` r makes each K_i ∈ [(1 − r) K_i, (1 + r) K_i]. A
// point with an uncertainty is judged on its worst case: the conditions with its α (the sup over
// the set) and its softest springs, ρ_local and the simulation on both corners of its set.
// Two axes move the digital controller (SPEC §2): `control_rate` [Hz] and `delay` [samples,
// rounded to the nearest whole one]; the simulation then runs sampled, the theory is unchanged.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "model/uncertainty.hpp"

namespace ejtune {

enum class RegionAxisName { stiffness_scale, kp_scale, kd_scale, beta, gamma, period, payload, stiffness_tolerance,
                             control_rate, delay };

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
  Eigen::VectorXd stiffness;  ///< K (nominal)
  GainSet set;                ///< K_P, K_D, β, γ, trigger
  Uncertainty uncertainty;    ///< the base arm's, with the payload and stiffness_tolerance axes applied
  Sampling sampling;          ///< the base's digital controller, with the control_rate and delay axes applied

  /// The springs the conditions use: the softest of the set, (1 − r_K) K.
  Eigen::VectorXd softestStiffness() const { return (1.0 - uncertainty.stiffness_tolerance) * stiffness; }
};

/// Applies x = xv and y = yv to the base point.
RegionSetting applyAxes(const RegionBase& base, const RegionAxis& x, double xv, const RegionAxis& y, double yv);

/// The arm at a point: K and the point's uncertainty (α of it is the point's α).
Arm pointArm(const RegionBase& base, const RegionSetting& setting);

/// The plants a point is simulated on: its arm when nothing is uncertain, else the two corners
/// (heaviest payload and links with the softest springs, lightest with the stiffest).
std::vector<Arm> pointPlants(const RegionBase& base, const RegionSetting& setting);

}  // namespace ejtune
