// What the user does not know about the arm (SPEC §5 "Uncertainty", §9 `uncertainty:`): a point
// payload of mass in [lo, hi] on the last link, each joint stiffness within ±r_K of its nominal
// value, each link mass (and its inertia) within ±r_m. The nominal arm is the one the file
// describes (no payload, every factor 1); a concrete plant of the set is the nominal arm with
// one value per parameter (PlantParameters), built by plantFor (model/uncertain_plant.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include <Eigen/Dense>

namespace YAML {
class Node;
}

namespace ejtune {

/// A point mass carried by the last link.
struct PayloadUncertainty {
  double mass_lower = 0.0;  ///< kg, ≥ 0
  double mass_upper = 0.0;  ///< kg, ≥ mass_lower
  /// Where it sits: planar [along, across] from the last joint [m] (default its tip [l_N, 0]);
  /// URDF [x, y, z] in the last link's frame [m] (default its origin). Empty: the default.
  Eigen::VectorXd at;
};

struct Uncertainty {
  std::optional<PayloadUncertainty> payload;
  double stiffness_tolerance = 0.0;  ///< r_K ∈ [0, 1): each K_i ∈ [(1 − r_K) K_i, (1 + r_K) K_i]
  double mass_tolerance = 0.0;       ///< r_m ∈ [0, 1): each link's mass and inertia × [1 − r_m, 1 + r_m]

  /// Nothing uncertain: the nominal arm is the only plant.
  bool empty() const { return !payload && stiffness_tolerance == 0.0 && mass_tolerance == 0.0; }
  /// Does g(q) depend on an uncertain parameter (so that α is a sup over them too)?
  bool changesGravity() const {
    return (payload && payload->mass_upper > 0.0) || mass_tolerance > 0.0;
  }
  /// {"payload": {"mass": [lo, hi], "at": [...]} | null, "stiffness": r_K, "mass": r_m}
  nlohmann::json toJson() const;
};

/// One plant of the set: a value for every uncertain parameter.
struct PlantParameters {
  double payload_mass = 0.0;        ///< kg
  Eigen::VectorXd stiffness_scale;  ///< K_i = stiffness_scale_i · K_i,nominal (N entries)
  Eigen::VectorXd mass_scale;       ///< m_i, I_i scaled by mass_scale_i (N entries)

  /// The nominal plant of an N-joint arm: no payload, every factor 1.
  static PlantParameters nominal(int n);
  /// {"payload_mass", "stiffness_scale": [...], "mass_scale": [...]}
  nlohmann::json toJson() const;
};

/// Checks of a value, shared by the arm-file reader and the command-line flags: an empty string
/// when the value is fine, else what is wrong with it.
std::string toleranceProblem(double r);                    ///< r ∈ [0, 1), finite
std::string payloadMassProblem(double lower, double upper);  ///< finite, 0 ≤ lower ≤ upper

/// Reads the arm file's `uncertainty:` mapping (SPEC §9). `planar` is the arm's kind (the length
/// of `at`: 2 planar, 3 URDF). Throws InputError naming `path`, the line and the field
/// (unknown or repeated keys, lo > hi, negative or non-finite values, r outside [0, 1), wrong
/// lengths).
Uncertainty readUncertainty(const YAML::Node& node, const std::string& path, bool planar);

}  // namespace ejtune
