// Which rest poses to record for `identify` (SPEC §8 `identify --plan N`): N poses within the
// joint limits that make the fits of analysis/identification.hpp well conditioned.
//
// The criterion is D-optimality: maximise log det of the information matrix of all parameters,
// which for the separate fits is Σ_blocks log det(Σ_poses x_b(q) x_b(q)ᵀ), with x_b the regressor
// rows of block b (per joint [1, u_j(q)], the payload Y(q)). The poses are picked from a seeded
// random candidate set inside the limits: greedy forward selection, then Fedorov exchange (swap a
// chosen pose for a candidate while that raises the criterion) until no swap helps or the pass
// budget is spent. Blocks that no pose of the candidate set can determine (a vertical first axis
// carries no gravity load whatever the pose) are left out and named.
//
// The expected standard errors are those of the fits at the planned poses for the given noise:
// σ²(XᵀX)⁻¹ with σ² = (2σ_enc² + s_j² σ_u²)/m for the springs (θ and q both noisy, and the torque
// regressor's own noise through the compliance s_j = 1/K_j) and σ_u²/m for the payload, m samples
// per pose. The torque u(q) is the arm's gravity with the payload it declares (the middle of its
// `uncertainty:` payload range, at its position), or none.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/arm.hpp"
#include "model/option_problem.hpp"

namespace ejtune {

/// Sensor noise of a rest-pose log (standard deviations of one sample).
struct RestNoise {
  double encoder = 1e-5;   ///< on q and on θ [rad]
  double torque = 0.05;    ///< on u [Nm]
  int samples = 1;         ///< samples averaged per pose
};

struct PosePlanOptions {
  int poses = 12;           ///< N to plan
  int candidates = 2000;    ///< random candidate poses drawn inside the limits
  std::uint64_t seed = 1;   ///< of the candidates
  int max_passes = 50;      ///< exchange passes (each tries every chosen pose against every candidate)
  bool payload = true;      ///< plan for the payload fit too
  RestNoise noise;

  /// Most poses / candidates a plan takes: an exchange pass costs poses × candidates small
  /// determinants, 1000 × 20000 of them is a few seconds.
  static constexpr int kMostPoses = 1000;
  static constexpr int kMostCandidates = 20000;
  std::optional<OptionProblem> problem() const;
  void validate() const { throwIfProblem(problem(), "PosePlanOptions"); }
};

/// Expected standard errors of identify's estimates at some poses (NaN: not determinable there).
struct ExpectedErrors {
  Eigen::VectorXd stiffness;  ///< [Nm/rad], N
  Eigen::VectorXd offset;     ///< [rad], N
  double payload_mass = NAN;  ///< [kg]
  Eigen::VectorXd payload_at; ///< [m] (NaN without a payload to locate)
  nlohmann::json toJson() const;
};

/// The plant the plan assumes: the arm with the middle of its declared payload range (none without).
Arm plannedPlant(const Arm& arm);

/// The expected errors of identify for these poses and that noise.
ExpectedErrors expectedErrors(const Arm& arm, const std::vector<Eigen::VectorXd>& poses, const RestNoise& noise,
                              bool payload = true);

struct PosePlan {
  std::string arm;
  std::vector<Eigen::VectorXd> poses;
  ExpectedErrors expected;
  /// The same for as many random poses (the median over 20 draws from the candidates' box), for
  /// comparison: what planning gains.
  ExpectedErrors random_median;
  std::vector<std::string> undeterminable;  ///< "K1", ...: no pose of the candidate set determines it
  double criterion = 0.0;                   ///< Σ log det at the plan
  int passes = 0;                           ///< exchange passes run
  bool budget_hit = false;                  ///< the pass budget ended the exchange
  RestNoise noise;

  /// {"poses": [[..], ..], "expected_stderr": {...}, "random_stderr": {...}, "undeterminable",
  ///  "criterion", "passes", "budget_hit", "noise": {...}}
  nlohmann::json toJson() const;
  /// The poses as a YAML list of {q: [...]} (what `identify --plan` writes as poses.yaml).
  std::string posesYaml() const;
  std::string briefReport() const;
  std::string fullReport() const;
};

PosePlan planRestPoses(const Arm& arm, const PosePlanOptions& options);

}  // namespace ejtune
