// `ejtune identify` (SPEC §8): the joint stiffness K, the encoder offsets o and the payload of an
// arm, from a log of rest poses (model/rest_log.hpp).
//
// At rest the motor and the link side balance: u = K (θ − q − o) = g(q; π), with π the payload's
// mass and first moments (analysis/payload_regressor.hpp). Both halves are linear, and they share
// no unknown, so they are two separate least-squares fits on the poses' mean samples:
//   springs, per joint j:  δ_j = θ_j − q_j = o_j + s_j u_j   (s_j = 1/K_j, the compliance)
//   payload:               u − g₀(q) = Y(q) π               (all joints of all poses stacked)
// The spring fit is the compliance form on purpose: a joint whose torque does not vary over the
// poses (a vertical first axis carries no gravity load) still gives its offset, the mean δ_j at
// u ≈ 0, and only its stiffness is undetermined. It uses the measured torque, not the model's, so
// K does not inherit an error of the link masses. Intervals are two-sided 95 % (Student's t on
// the fit's residual degrees of freedom); K's is the exact image of the compliance's interval,
// the payload position's is first-order (a = first moment / mass).
//
// What the data cannot determine is reported as such and gets no number: a parameter in the null
// space of its regressor, or one whose 95 % interval is too wide to mean anything (the rules are
// the constants below, each with its reason).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/arm.hpp"
#include "model/option_problem.hpp"
#include "model/rest_log.hpp"

namespace ejtune {

/// K_j is determined when its compliance's 95 % interval lies within ŝ ± ŝ/2, i.e. K̂'s interval
/// within [2/3, 2] K̂: a stiffness known to less than a factor of two is no stiffness at all,
/// and pure noise (a joint without load) passes this only with probability ~1e-4.
inline constexpr double kWidestCompliance = 0.5;
/// An offset is determined when its 95 % half-width is at most 10 mrad: encoder offsets are a
/// few mrad, and a bracket wider than 10 mrad says nothing about one.
inline constexpr double kWidestOffset = 1e-2;
/// The payload mass is determined when its 95 % half-width is at most half the larger of the
/// estimate and the last link's own mass (what "a payload" means on that link).
inline constexpr double kWidestMass = 0.5;
/// A payload position component is determined when the mass is (and its interval excludes 0)
/// and its 95 % half-width is at most 10 cm: a tool's centre of mass known to less is not known.
inline constexpr double kWidestPosition = 0.1;

struct IdentificationOptions {
  bool payload = true;  ///< fit the payload (false: `--payload none`, g₀ is taken as exact)

  std::optional<OptionProblem> problem() const { return std::nullopt; }
  void validate() const { throwIfProblem(problem(), "IdentificationOptions"); }
};

/// One identified number: absent when undetermined (then `reason` says why).
struct Estimate {
  std::optional<double> value;
  double standard_error = 0.0;         ///< standard error (first-order for derived quantities)
  double lower = 0.0, upper = 0.0;      ///< 95 % interval
  std::string reason;                   ///< why it is undetermined
  nlohmann::json valueJson() const;     ///< the value or null
  nlohmann::json intervalJson() const;  ///< [lo, hi] or null
};

struct IdentificationResult {
  std::string arm;
  int poses = 0, samples = 0;
  std::vector<Estimate> stiffness;  ///< K_j [Nm/rad]
  std::vector<Estimate> offset;     ///< o_j [rad]
  bool payload_fitted = false;
  Estimate payload_mass;            ///< [kg]
  std::vector<Estimate> payload_at; ///< [m], 2 (planar) or 3 (URDF) entries
  double condition_number = 0.0;    ///< of all regressors, columns scaled to unit length
  Eigen::VectorXd residual_rms;     ///< u − g(q; π̂) per joint over the poses [Nm]
  Eigen::VectorXd spring_residual_rms;  ///< δ − (ô + ŝ u) per joint [rad]
  Eigen::MatrixXd measured_torque;  ///< poses × N: the poses' mean u
  Eigen::MatrixXd fitted_torque;    ///< poses × N: g(q; π̂)
  std::vector<std::string> pose_labels;

  /// Names of the undetermined parameters: "K1", "o3", "payload.mass", "payload.at".
  std::vector<std::string> undetermined() const;
  /// SPEC §8 identify JSON.
  nlohmann::json toJson() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

/// What an identification says as arm-file data (SPEC §8 `identify --out`).
struct IdentifiedArm {
  /// K̂ where determined, the arm's nominal K elsewhere.
  Eigen::VectorXd stiffness;
  /// Payload mass range: the 95 % interval (clipped at 0) when determined; at: the estimate where
  /// determined. Stiffness tolerance: the widest relative 95 % interval of a determined K. What
  /// the data did not determine is the arm's own (`notes` says which).
  Uncertainty uncertainty;
  std::vector<std::string> notes;
};
IdentifiedArm identifiedArm(const Arm& arm, const IdentificationResult& result);

/// Fits the log. The log's dof must be the arm's (std::invalid_argument otherwise).
IdentificationResult identify(const Arm& arm, const RestLog& log, const IdentificationOptions& options = {});

}  // namespace ejtune
