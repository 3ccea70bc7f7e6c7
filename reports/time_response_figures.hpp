// The seed report's figure kinds for one closed-loop run (its Figures 5–22): joint errors,
// θ and the deflection δ = θ − q, applied torques, the learned feed-forward u_i against g(q_d),
// the learned motor reference θ_{d,i} against q_d, and PD against the iterative scheme.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/simulation_result.hpp"
#include "reports/figure.hpp"

namespace ejtune {

struct TimeResponse {
  std::string label;                         ///< caption prefix, e.g. "medium"
  const SimulationResult* run = nullptr;     ///< the run, with its series recorded
  const SimulationResult* baseline = nullptr;  ///< optional PD run on the same scenario, series recorded
  Eigen::VectorXd q_desired;                 ///< q_d
  Eigen::VectorXd gravity_at_target;         ///< g(q_d): what u_i should learn
  Eigen::VectorXd stiffness;                 ///< K: θ_{d,i} should tend to q_d + K⁻¹ g(q_d)
};

/// The figures for one run, named PREFIX-errors, PREFIX-theta-delta, PREFIX-torques and, for a
/// learning controller, PREFIX-learned-u and PREFIX-theta-d; PREFIX-pd-vs-iterative with a
/// baseline. Nothing is written yet (see writeFigure).
std::vector<Figure> timeResponseFigures(const std::string& prefix, const TimeResponse& input);

}  // namespace ejtune
