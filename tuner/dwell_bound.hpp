// Strict mode's dwell (SPEC §5 "The workspace"): conditions (a)–(d) are proven for iterations
// that reach rest (the infinite-dwell map, SPEC §4). A timer ends every iteration after T
// seconds whether the arm has settled or not, and with T too short the iteration can cycle
// (seed arm, medium K, T = 0.52 s: 0.22 → 0.43 → 0.57 → 0.29 rad on a fifth of the workspace).
// So strict tuning only admits periods that let the slowest inner-loop mode settle:
//   T ≥ S + T_settle,  T_settle = ln(1/settle_factor) / σ_min,
// S the reference ramp, σ_min the smallest decay rate −Re λ of the closed loop (motor PD with
// θ_d and u held, linearization.hpp) over a set of rest points of the domain.
//
// What this does and does not prove. It is a bound on the *linearised* inner loop at the rest
// points it was evaluated at: the targets of the tuning scenarios and seeded samples of the
// joint domain — sampled, not certified over the whole domain (the slowest mode varies smoothly
// with q through M(q) and ∂g/∂q, and the samples cover the box, but no enclosure bounds it in
// between). Nor does a residual of settle_factor of the first transient make the iteration end
// exactly at rest: convergence of the finite-dwell scheme over the workspace is then what the
// verification shows on its N pairs, and the result says so (TuneResult::claim).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/gain_set.hpp"
#include "model/elastic_plant.hpp"
#include "analysis/linearization.hpp"
#include "tuner/scenario_set.hpp"
#include "tuner/search_space.hpp"
#include "tuner/workspace.hpp"

namespace ejtune {

/// The residual of the slowest mode at which an iteration counts as settled: 2 %, the control
/// textbooks' settling time (4/σ for a first-order mode, here ln 50/σ ≈ 3.9/σ).
inline constexpr double kSettleFactor = 0.02;
/// Rest points sampled from the workspace box beside the scenarios' targets.
inline constexpr int kDwellRestSamples = 24;

class DwellBound {
 public:
  DwellBound() = default;
  /// Linearizes the plant at the targets of `scenarios` and at `samples` seeded points of the
  /// box's targets.
  DwellBound(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios, const WorkspaceBox& box,
             int samples = kDwellRestSamples, std::uint64_t seed = 1);

  bool empty() const { return rest_points_.empty(); }
  std::size_t restPoints() const { return rest_points_.size(); }
  /// The closed loop linearised at each rest point (the sampled-loop gate checks the same points).
  const std::vector<LinearizedPlant>& linearizations() const { return rest_points_; }
  /// The largest T_settle over the rest points for the motor PD K_P' = K_P/β, K_D [s]; +∞ when
  /// the linear loop is not stable at one of them.
  double settleTime(const Eigen::VectorXd& kp_over_beta, const Eigen::VectorXd& kd) const;
  /// The shortest admissible timer period: ramp + settleTime.
  double minPeriod(const Candidate& c) const { return c.ramp + settleTime(c.kp_over_beta, c.kd); }
  /// The candidate with its period raised to minPeriod where it is shorter (timer and either).
  Candidate admit(Candidate c) const;

 private:
  std::vector<LinearizedPlant> rest_points_;
};

/// What strict tuning claims, and on what (TuneResult::claim, tune.json "claim").
struct StrictClaim {
  bool conditions_proven = false;   ///< (a)–(d) hold with the certified α
  bool dwell_settles = false;       ///< every iteration lasts ≥ ramp + T_settle (timer)
  double period = 0.0, ramp = 0.0;  ///< the tuned T and S [s]
  double settle_time = 0.0;         ///< T_settle of the tuned gains [s]
  std::size_t rest_points = 0;      ///< where the settle time was bounded (sampled, not certified)
  int verified_pairs = 0;           ///< the workspace pairs the verification ran
  int verified_converged = 0;
  std::string statement;            ///< one sentence: what is proven, what is only simulated

  nlohmann::json toJson() const;
};

/// The claim for tuned gains: strict, (a)–(d) holding with a certified α, and (timer, either)
/// T ≥ S + T_settle over the dwell bound's rest points, or the velocity trigger; `pairs` and
/// `converged`: the workspace sample the verification ran.
StrictClaim strictClaim(bool strict, bool conditions_hold, bool alpha_certified, const GainSet& gains,
                        const DwellBound& dwell, int pairs, int converged);

}  // namespace ejtune
