#include "analysis/dop853_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "analysis/dop853_tableau.hpp"
#include "analysis/ode_jacobian.hpp"

namespace ejtune {

Dop853Stepper::Dop853Stepper(double absolute_tolerance, double relative_tolerance)
    : absolute_tolerance_(absolute_tolerance), relative_tolerance_(relative_tolerance), stages_(13) {}

bool Dop853Stepper::tryStep(const OdeSystem& system, OdeState& x, double& t, double& dt) {
  using namespace dop853;
  const std::size_t m = x.size();
  if (stage_state_.size() != m) {
    for (auto& k : stages_) k.assign(m, 0.0);
    stage_state_.assign(m, 0.0);
    next_state_.assign(m, 0.0);
    have_first_stage_ = false;
  }
  if (!have_first_stage_) {
    system(x, stages_[0], t);
    have_first_stage_ = true;
  }
  const double h = std::min(dt, stable_step_);
  for (int s = 1; s < 12; ++s) {
    for (std::size_t j = 0; j < m; ++j) {
      double increment = 0.0;
      for (int r = 0; r < s; ++r) increment += kA[s][r] * stages_[r][j];
      stage_state_[j] = x[j] + h * increment;
    }
    system(stage_state_, stages_[s], t + kC[s] * h);
  }
  for (std::size_t j = 0; j < m; ++j) {
    double increment = 0.0;
    for (int r = 0; r < 12; ++r) increment += kB[r] * stages_[r][j];
    next_state_[j] = x[j] + h * increment;
  }
  system(next_state_, stages_[12], t + h);

  double err5 = 0.0, err3 = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    double e5 = 0.0, e3 = 0.0;
    for (int r = 0; r < 13; ++r) {
      e5 += kE5[r] * stages_[r][j];
      e3 += kE3[r] * stages_[r][j];
    }
    const double scale = absolute_tolerance_ +
                         relative_tolerance_ * std::max(std::abs(x[j]), std::abs(next_state_[j]));
    err5 += (e5 / scale) * (e5 / scale);
    err3 += (e3 / scale) * (e3 / scale);
  }
  double error = 0.0;
  if (err5 > 0.0 || err3 > 0.0)
    error = std::abs(h) * err5 / std::sqrt((err5 + 0.01 * err3) * static_cast<double>(m));

  constexpr double safety = 0.9, min_factor = 0.2, max_factor = 10.0, exponent = -1.0 / 8.0;
  if (error <= 1.0 || !std::isfinite(error)) {
    double factor = error == 0.0 ? max_factor : std::min(max_factor, safety * std::pow(error, exponent));
    if (last_rejected_ || !std::isfinite(error)) factor = std::min(1.0, factor);
    x.swap(next_state_);
    std::swap(stages_[0], stages_[12]);  // first same as last
    t += h;
    dt = std::min(h * factor, stable_step_);
    last_rejected_ = false;
    return true;
  }
  dt = h * std::max(min_factor, safety * std::pow(error, exponent));
  last_rejected_ = true;
  return false;
}

void Dop853Stepper::restart(const OdeSystem& system, const OdeState& x, double t) {
  have_first_stage_ = false;
  last_rejected_ = false;
  stable_step_ = std::numeric_limits<double>::infinity();
  const int m = static_cast<int>(x.size());
  if (m == 0 || m > kMaxStabilityStates) return;
  // ∂f/∂x by forward differences, one column per state: m evaluations, once per restart.
  OdeState f0(x.size());
  system(x, f0, t);
  Eigen::MatrixXd jacobian;
  odeJacobian(system, x, t, f0, jacobian, 1e-7);
  if (!jacobian.allFinite()) return;
  const double spectral_radius =
      Eigen::EigenSolver<Eigen::MatrixXd>(jacobian, false).eigenvalues().cwiseAbs().maxCoeff();
  if (spectral_radius > 0.0 && std::isfinite(spectral_radius))
    stable_step_ = kStabilitySafety * kImaginaryStabilityBound / spectral_radius;
}

}  // namespace ejtune
