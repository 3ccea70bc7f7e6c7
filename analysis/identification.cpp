// The two least-squares fits of `identify` (analysis/identification.hpp).
#include "analysis/identification.hpp"

#include <cmath>
#include <stdexcept>

#include "analysis/linear_fit.hpp"
#include "analysis/payload_regressor.hpp"
#include "model/text_format.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

Estimate undetermined(const std::string& reason) {
  Estimate e;
  e.reason = reason;
  return e;
}

Estimate interval(double value, double standard_error, double t) {
  Estimate e;
  e.value = value;
  e.standard_error = standard_error;
  e.lower = value - t * standard_error;
  e.upper = value + t * standard_error;
  return e;
}

// K_j = 1/s_j from the compliance fit δ = o + s u (parameters [o, s]).
Estimate stiffnessFrom(const LinearFit& fit, double t, double torque_spread, int joint) {
  const std::string name = "K" + std::to_string(joint + 1);
  if (!fit.identifiable[1] || fit.dof < 1)
    return undetermined("the torque on joint " + std::to_string(joint + 1) + " is the same in every pose");
  const double s = fit.estimate[1], se = fit.standardError(1);
  if (!(s > 0.0) || t * se > kWidestCompliance * s)
    return undetermined("the torque on joint " + std::to_string(joint + 1) + " varies by " +
                        formatNumber(torque_spread) + " Nm over the poses, too little against the noise (the 95 % "
                        "interval of 1/" + name + " is [" + formatNumber(s - t * se) + ", " + formatNumber(s + t * se) +
                        "] rad/Nm)");
  Estimate e;
  e.value = 1.0 / s;
  e.standard_error = se / (s * s);
  e.lower = 1.0 / (s + t * se);  // the exact image of s's interval under 1/s (s − t·se > 0 here)
  e.upper = 1.0 / (s - t * se);
  return e;
}

Estimate offsetFrom(const LinearFit& fit, double t, int joint) {
  if (!fit.identifiable[0] || fit.dof < 1)
    return undetermined("δ" + std::to_string(joint + 1) + " = θ − q cannot be told from the spring's stretch");
  const double se = fit.standardError(0);
  if (t * se > kWidestOffset)
    return undetermined("its 95 % interval would be ±" + formatNumber(t * se) + " rad (the torque on joint " +
                        std::to_string(joint + 1) + " is far from zero in every pose and its stiffness unknown)");
  return interval(fit.estimate[0], se, t);
}

struct SpringFits {
  std::vector<Estimate> stiffness, offset;
  Eigen::VectorXd residual_rms;
  std::vector<double> singular_values;
};

SpringFits fitSprings(const RestLog& log) {
  const int n = log.dof, poses = static_cast<int>(log.poses.size());
  SpringFits out;
  out.residual_rms.resize(n);
  for (int j = 0; j < n; ++j) {
    Eigen::MatrixXd X(poses, 2);
    Eigen::VectorXd delta(poses);
    for (int p = 0; p < poses; ++p) {
      const RestPose& pose = log.poses[p];
      X(p, 0) = 1.0;
      X(p, 1) = pose.u[j];
      delta[p] = pose.theta[j] - pose.q[j];
    }
    const LinearFit fit = fitLinear(X, delta);
    const double t = fit.dof >= 1 ? studentT975(fit.dof) : INFINITY;
    out.stiffness.push_back(stiffnessFrom(fit, t, X.col(1).maxCoeff() - X.col(1).minCoeff(), j));
    out.offset.push_back(offsetFrom(fit, t, j));
    out.residual_rms[j] = std::sqrt(fit.residual.squaredNorm() / poses);
    for (int k = 0; k < fit.singular_values.size(); ++k) out.singular_values.push_back(fit.singular_values[k]);
  }
  return out;
}

struct PayloadFit {
  Estimate mass;
  std::vector<Estimate> at;
  Eigen::VectorXd moments;  // π̂ (the minimum-norm solution)
  std::vector<double> singular_values;
};

// a_k = h_k / m with first-order (delta-method) variance from cov(m, h).
Estimate positionFrom(const LinearFit& fit, int k, double t) {
  const double m = fit.estimate[0], h = fit.estimate[k + 1], a = h / m;
  const double var = (fit.covariance(k + 1, k + 1) - 2 * a * fit.covariance(0, k + 1) + a * a * fit.covariance(0, 0)) / (m * m);
  const double se = std::sqrt(std::max(var, 0.0));
  if (!fit.identifiable[k + 1]) return undetermined("the poses cannot tell this first moment from the others");
  if (t * se > kWidestPosition) return undetermined("its 95 % interval would be ±" + formatNumber(t * se) + " m");
  return interval(a, se, t);
}

PayloadFit fitPayload(const Arm& arm, const RestLog& log, const PayloadRegressor& regressor) {
  const int n = log.dof, poses = static_cast<int>(log.poses.size()), P = regressor.parameters();
  Eigen::MatrixXd Y(n * poses, P);
  Eigen::VectorXd r(n * poses);
  for (int p = 0; p < poses; ++p) {
    Y.middleRows(p * n, n) = regressor.columns(log.poses[p].q);
    r.segment(p * n, n) = log.poses[p].u - regressor.nominal(log.poses[p].q);
  }
  const LinearFit fit = fitLinear(Y, r);
  const double t = fit.dof >= 1 ? studentT975(fit.dof) : INFINITY;
  PayloadFit out;
  for (int k = 0; k < fit.singular_values.size(); ++k) out.singular_values.push_back(fit.singular_values[k]);
  const double link_mass = arm.kind == ArmKind::planar ? arm.links.back().mass : arm.urdf_joints.back().mass;
  const double m = fit.estimate[0], se = fit.standardError(0);
  if (!fit.identifiable[0] || fit.dof < 1)
    out.mass = undetermined("the poses cannot tell the payload's mass from its position");
  else if (t * se > kWidestMass * std::max(std::abs(m), link_mass))
    out.mass = undetermined("its 95 % interval would be ±" + formatNumber(t * se) + " kg");
  else out.mass = interval(m, se, t);
  for (int k = 0; k + 1 < P; ++k) {
    if (!out.mass.value) out.at.push_back(undetermined("the payload mass is undetermined"));
    else if (!(out.mass.lower > 0.0)) out.at.push_back(undetermined("the payload mass may be zero"));
    else out.at.push_back(positionFrom(fit, k, t));
  }
  out.moments = fit.estimate;  // the fit's prediction, determined or not (the figure's fitted torque)
  return out;
}

double conditionOf(const std::vector<double>& singular_values) {
  double lo = INFINITY, hi = 0.0;
  for (double s : singular_values) lo = std::min(lo, s), hi = std::max(hi, s);
  return lo > 0.0 ? hi / lo : INFINITY;
}

// Measured against fitted torque per pose, and the rms of their difference per joint.
void torqueResiduals(const RestLog& log, const PayloadRegressor& regressor, const Eigen::VectorXd& moments,
                     IdentificationResult& r) {
  const int n = log.dof, poses = static_cast<int>(log.poses.size());
  r.measured_torque.resize(poses, n);
  r.fitted_torque.resize(poses, n);
  for (int p = 0; p < poses; ++p) {
    const Eigen::VectorXd& q = log.poses[p].q;
    r.measured_torque.row(p) = log.poses[p].u.transpose();
    Eigen::VectorXd g = regressor.nominal(q);
    if (moments.size()) g += regressor.columns(q) * moments;
    r.fitted_torque.row(p) = g.transpose();
    r.pose_labels.push_back(log.poses[p].label);
  }
  r.residual_rms = ((r.measured_torque - r.fitted_torque).colwise().squaredNorm() / poses).cwiseSqrt().transpose();
}

}  // namespace

IdentificationResult identify(const Arm& arm, const RestLog& log, const IdentificationOptions& options) {
  options.validate();
  if (log.dof != arm.dof()) throw std::invalid_argument("identify: the log's joints differ from the arm's");
  IdentificationResult r;
  r.arm = arm.name;
  r.poses = static_cast<int>(log.poses.size());
  r.samples = log.rows;
  SpringFits springs = fitSprings(log);
  r.stiffness = std::move(springs.stiffness);
  r.offset = std::move(springs.offset);
  r.spring_residual_rms = springs.residual_rms;
  std::vector<double> singular_values = springs.singular_values;
  const PayloadRegressor regressor(arm);
  Eigen::VectorXd moments;
  if (options.payload) {
    PayloadFit payload = fitPayload(arm, log, regressor);
    r.payload_fitted = true;
    r.payload_mass = payload.mass;
    r.payload_at = payload.at;
    moments = payload.moments;
    singular_values.insert(singular_values.end(), payload.singular_values.begin(), payload.singular_values.end());
  }
  r.condition_number = conditionOf(singular_values);
  torqueResiduals(log, regressor, moments, r);
  return r;
}

}  // namespace ejtune

namespace ejtune {
namespace {

// The widest relative 95 % interval over the determined stiffnesses, as r_K.
double stiffnessTolerance(const IdentificationResult& r) {
  double widest = 0.0;
  for (const Estimate& e : r.stiffness)
    if (e.value) widest = std::max({widest, e.upper / *e.value - 1.0, 1.0 - e.lower / *e.value});
  constexpr double kLargestTolerance = 0.99;  // the arm file's r_K must be < 1
  return std::min(widest, kLargestTolerance);
}

void identifiedPayload(const Arm& arm, const IdentificationResult& r, IdentifiedArm& out) {
  if (!r.payload_fitted || !r.payload_mass.value) {
    out.notes.push_back(r.payload_fitted ? "payload mass undetermined: the arm file's payload range is kept"
                                         : "payload not fitted (--payload none): the arm file's payload range is kept");
    return;
  }
  PayloadUncertainty payload;
  payload.mass_lower = std::max(0.0, r.payload_mass.lower);
  payload.mass_upper = std::max(payload.mass_lower, r.payload_mass.upper);
  payload.at = payloadPosition(arm);
  for (size_t k = 0; k < r.payload_at.size(); ++k) {
    if (r.payload_at[k].value) payload.at[k] = *r.payload_at[k].value;
    else out.notes.push_back("payload position component " + std::to_string(k) + " undetermined: kept at " +
                             formatNumber(payload.at[k]) + " m");
  }
  out.uncertainty.payload = payload;
}

}  // namespace

IdentifiedArm identifiedArm(const Arm& arm, const IdentificationResult& r) {
  IdentifiedArm out;
  out.stiffness = arm.drives.stiffness;
  out.uncertainty = arm.uncertainty;
  for (size_t j = 0; j < r.stiffness.size(); ++j) {
    if (r.stiffness[j].value) out.stiffness[j] = *r.stiffness[j].value;
    else out.notes.push_back("K" + std::to_string(j + 1) + " undetermined: the arm file's " +
                             formatNumber(arm.drives.stiffness[j]) + " Nm/rad is kept");
  }
  out.uncertainty.stiffness_tolerance = stiffnessTolerance(r);
  out.uncertainty.payload.reset();
  if (arm.uncertainty.payload) out.uncertainty.payload = arm.uncertainty.payload;
  identifiedPayload(arm, r, out);
  return out;
}

}  // namespace ejtune
