// Stage 1's smooth surrogate of the convergence time (SPEC §5), from the closed loop linearized
// at each scenario's q_d:
//   dwell model (default): ρ_T = spectral radius of the finite-dwell iteration map (dwell_map.hpp),
//     e_1 = ‖q-part of M z_0‖∞ the link error after the first iteration (z_0: the scenario's
//     start, with u_0 = 0 and θ_{d,0} = q_d), and
//       t ≈ T (1 + ln(1 + e_1/tol) / κ(ρ_T)),   κ(ρ) = −ln ρ (continued linearly past ρ ≈ 1),
//     i.e. the period times the iterations the local contraction needs.
//   settle model: the 2 % settling time of the slowest closed-loop mode, t_s = ln 50/σ, as the
//     period, times the iterations ρ_local (infinite dwell, SPEC §4) needs:
//       t ≈ t_s (1 + ln(1 + e_0/tol) / κ(ρ_local)),   e_0 = ‖q_d − q_0‖∞.
// The worst case over scenarios is smoothed as a p-norm (p = 8) so that Ipopt sees one smooth
// function.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/gain_set.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "analysis/linearization.hpp"
#include "analysis/sampled_loop.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune {

enum class SurrogateKind { dwell, settle };
std::string toString(SurrogateKind kind);

/// The closed-loop data of a candidate that the surrogate reads. K_P and β enter only as K_P/β.
struct SurrogateGains {
  Eigen::VectorXd kp_over_beta;  ///< K_P' = K_P/β
  Eigen::VectorXd kd;            ///< K_D
  double period = 3.0;           ///< T (dwell model; the settle model sets T = t_s)
  double ramp = 0.0;             ///< S
};

/// What the surrogate predicts for one candidate, worst over the scenarios.
struct Prediction {
  std::string surrogate;         ///< "dwell" or "settle": which one stage 1 minimized
  double time = 0.0;             ///< predicted convergence time [s] (the objective, worst case)
  double period = 0.0;           ///< the T it assumes [s]
  double iterations = 0.0;       ///< predicted iterations (worst case)
  double rho_dwell = 0.0;        ///< largest ρ_T over the scenarios
  double decay_rate = 0.0;       ///< smallest σ = −max Re λ(A) over the scenarios [1/s]
  double settling_time = 0.0;    ///< ln 50/σ [s] (2 % of the slowest mode)
  std::optional<double> rho_local;          ///< largest ρ_local over the scenarios' q_d
  std::optional<double> settle_model_time;  ///< the settle model's prediction [s]
  nlohmann::json toJson() const;
  std::string briefReport() const;
};

class Surrogate {
 public:
  /// ρ_local(K_P, β, q_d) for the settle model (the infinite-dwell map of analysis/).
  using RhoLocal = std::function<double(const IterativeGains&, const Eigen::VectorXd& q_desired)>;

  Surrogate(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios, double tolerance,
            SurrogateKind kind, RhoLocal rho_local);

  SurrogateKind kind() const { return kind_; }

  /// With a digital controller (SPEC §2) the prediction sees the sampled loop: the settle model's
  /// rate is the sampled one, σ = −ln ρ_sampled · rate (analysis/sampled_loop.hpp), and a loop
  /// unstable as sampled is predicted unstable in both models.
  void setSampling(const Sampling& sampling);

  /// The objective: smoothed worst-case predicted time [s]. Large, finite values where the
  /// linearized loop is unstable or the iteration does not contract.
  double objective(const SurrogateGains& gains) const;

  /// The settle model's period for these gains: ln 50/σ (worst scenario).
  double settlePeriod(const SurrogateGains& gains) const;

  /// Everything about one candidate (both models), for the report.
  Prediction predict(const GainSet& set) const;

  /// Keeps the `count` scenarios with the largest predicted time at `gains` (stage 1's cost
  /// grows with the number of scenarios; the worst ones decide the objective).
  void keepWorst(const SurrogateGains& gains, std::size_t count);
  std::size_t cases() const { return cases_.size(); }

 private:
  struct Case {
    LinearizedPlant linear;
    Eigen::VectorXd z0;      // [ξ0, w0, d0] at the start of iteration 1
    double start_error;      // e_0 = ‖q_d − q_0‖∞
    HeldPlant held;          // the plant over one sample, with a digital controller
  };
  /// σ of the slowest mode [1/s]: continuous, or sampled; ≤ 0 when not stable.
  double decayRate(const Case& c, const SurrogateGains& g) const;
  double dwellTime(const Case& c, const SurrogateGains& g, double* rho, double* iterations) const;
  double settleTime(const Case& c, const SurrogateGains& g, double* rho, double* iterations) const;

  std::vector<Case> cases_;
  double tolerance_;
  SurrogateKind kind_;
  RhoLocal rho_local_;
  Sampling sampling_;
};

/// κ(ρ) = −ln ρ for ρ ≤ 0.99, continued with its tangent beyond and floored at 1e-4, so that a
/// non-contracting iteration gets a large, finite, still-smooth iteration count.
double contractionRate(double rho);

}  // namespace ejtune
