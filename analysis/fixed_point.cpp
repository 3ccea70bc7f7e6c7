#include "analysis/fixed_point.hpp"

#include <cmath>
#include <limits>

#include "analysis/run_observer.hpp"

namespace ejtune {

namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// The updates at t + k·period, k ≥ 1, before the horizon's end (none at the end itself, as in the
// simulated part), counted without a loop over them; a count past what a long holds saturates.
long updatesBefore(double end, double t, double period) {
  const double span = end - t;
  if (!(span > 0.0)) return 0;
  const double whole = std::ceil(span / period) - 1.0;
  if (whole >= static_cast<double>(std::numeric_limits<long>::max())) return std::numeric_limits<long>::max();
  long count = static_cast<long>(std::max(0.0, whole));
  while (t + static_cast<double>(count + 1) * period < end) ++count;  // rounding of span / period
  while (count > 0 && t + static_cast<double>(count) * period >= end) --count;
  return count;
}

}  // namespace

FixedPointWatch::FixedPointWatch(const ElasticJointPlant& plant, const IterativeGains& gains,
                                 const Eigen::VectorXd& q_desired, const SimulationOptions& options)
    : n_(plant.dof()),
      q_desired_(q_desired),
      theta_star_(plant.restingMotorPosition(q_desired)),
      u_star_(plant.stiffness().cwiseProduct(theta_star_ - q_desired)),
      stiffness_(plant.stiffness()),
      law_gain_(gains.kp / gains.beta),
      atol_(options.absolute_tolerance),
      rtol_(options.relative_tolerance),
      duration_(options.duration),
      last_u_(Eigen::VectorXd::Zero(n_)),
      last_theta_d_(q_desired) {}

double FixedPointWatch::resolution(double value) const {
  const double magnitude = std::abs(value);
  return std::max(atol_ + rtol_ * magnitude, kRoundingUlps * kEpsilon * std::max(1.0, magnitude));
}

double FixedPointWatch::torqueResolution(int j, double theta, double u) const {
  return (stiffness_[j] + law_gain_[j]) * resolution(theta) + kRoundingUlps * kEpsilon * std::abs(u);
}

bool FixedPointWatch::atFixedPoint(const double* x, const Eigen::VectorXd& u, const Eigen::VectorXd& theta_d) const {
  auto within = [&](double value, double target) { return std::abs(value - target) <= resolution(value); };
  for (int j = 0; j < n_; ++j) {
    const double q = x[j], theta = x[n_ + j], tau = torqueResolution(j, theta, u[j]);
    const bool at_rest = within(x[2 * n_ + j], 0.0) && within(x[3 * n_ + j], 0.0);
    const bool at_point = within(q, q_desired_[j]) && within(theta, theta_star_[j]) &&
                          std::abs(u[j] - u_star_[j]) <= tau;
    const bool unchanged = std::abs(theta_d[j] - last_theta_d_[j]) <= resolution(theta) &&
                           std::abs(u[j] - last_u_[j]) <= tau;
    if (!(at_rest && at_point && unchanged)) return false;
  }
  return true;
}

bool FixedPointWatch::controllerAtRest(const Eigen::VectorXd& velocity_estimate, const Eigen::VectorXd& applied,
                                       const Eigen::VectorXd& commanded, const Eigen::VectorXd& u) const {
  for (int j = 0; j < n_; ++j) {
    const double tau = torqueResolution(j, theta_star_[j], u[j]);
    if (std::abs(velocity_estimate[j]) > resolution(velocity_estimate[j]) || std::abs(applied[j] - commanded[j]) > tau)
      return false;
  }
  return true;
}

FastForward FixedPointWatch::rest(double t, double period, const double* x) const {
  FastForward f;
  f.from = t;
  f.period = period;
  f.updates = updatesBefore(duration_ - timeTolerance(duration_), t, period);
  f.last_update = t + static_cast<double>(f.updates) * period;
  for (int j = 0; j < n_; ++j) {
    f.deviation = std::max({f.deviation, std::abs(x[j] - q_desired_[j]), std::abs(x[n_ + j] - theta_star_[j])});
    f.resolution = std::max({f.resolution, resolution(x[j]), resolution(x[n_ + j])});
  }
  return f;
}

std::optional<FastForward> FixedPointWatch::update(double t, const double* x, const Eigen::VectorXd& u,
                                                   const Eigen::VectorXd& theta_d, bool loop_ready) {
  const double period = t - last_time_;
  const bool at_fixed_point = loop_ready && atFixedPoint(x, u, theta_d);
  const bool repeats = at_fixed_point && last_at_fixed_point_ && std::abs(period - last_period_) <= timeTolerance(t);
  last_at_fixed_point_ = at_fixed_point;
  last_period_ = period;
  last_time_ = t;
  last_u_ = u;
  last_theta_d_ = theta_d;
  if (!repeats) return std::nullopt;
  return rest(t, period, x);
}

std::optional<FixedPointWatch> fixedPointWatch(const ElasticJointPlant& plant, const Controller& controller,
                                               const Eigen::VectorXd& q_desired, const SimulationOptions& options) {
  const auto* iterative = dynamic_cast<const IterativeController*>(&controller);
  if (!options.fast_forward || !iterative) return std::nullopt;
  if (options.sampling.sampled() && options.sampling.position_noise > 0.0) return std::nullopt;
  return FixedPointWatch(plant, iterative->gains(), q_desired, options);
}

}  // namespace ejtune
