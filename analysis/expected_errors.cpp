// Expected standard errors of identify's fits at given poses (analysis/pose_plan.hpp).
#include <cmath>

#include "analysis/payload_regressor.hpp"
#include "analysis/pose_plan.hpp"
#include "model/text_format.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

// Spring fit δ = o + s u of one joint: σ²(XᵀX)⁻¹ with X = [1, u].
void springErrors(const Eigen::VectorXd& u, double stiffness, const RestNoise& noise, double& se_k, double& se_o,
                  double largest_torque) {
  const double n = static_cast<double>(u.size());
  const double s = 1.0 / stiffness;
  const double variance = (2 * noise.encoder * noise.encoder + s * s * noise.torque * noise.torque) / noise.samples;
  const double spread = u.maxCoeff() - u.minCoeff();
  if (!(spread > 1e-9 * std::max(1.0, largest_torque))) {  // no load variation: only the offset
    se_k = NAN;
    se_o = std::sqrt(variance / n);
    return;
  }
  Eigen::Matrix2d info;
  info << n, u.sum(), u.sum(), u.squaredNorm();
  const Eigen::Matrix2d cov = variance * info.inverse();
  se_o = std::sqrt(cov(0, 0));
  se_k = std::sqrt(cov(1, 1)) * stiffness * stiffness;  // K = 1/s: se_K = se_s / s²
}

// Payload fit u − g₀ = Y π: (σ_u²/m)(YᵀY)⁻¹, and a = h/m to first order at the declared payload.
void payloadErrors(const Arm& arm, const std::vector<Eigen::VectorXd>& poses, const RestNoise& noise, ExpectedErrors& e) {
  const PayloadRegressor regressor(arm);
  const int n = arm.dof(), P = regressor.parameters();
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(P, P);
  for (const auto& q : poses) {
    const Eigen::MatrixXd Y = regressor.columns(q);
    info += Y.transpose() * Y;
  }
  e.payload_at = Eigen::VectorXd::Constant(P - 1, NAN);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(info);
  if (lu.rank() < P) return;
  const Eigen::MatrixXd cov = noise.torque * noise.torque / noise.samples * lu.inverse();
  e.payload_mass = std::sqrt(cov(0, 0));
  const double m = arm.uncertainty.payload ? 0.5 * (arm.uncertainty.payload->mass_lower + arm.uncertainty.payload->mass_upper) : 0.0;
  if (!(m > 0.0)) return;
  const Eigen::VectorXd at = payloadPosition(arm);
  for (int k = 0; k + 1 < P; ++k)
    e.payload_at[k] = std::sqrt(std::max(0.0, cov(k + 1, k + 1) - 2 * at[k] * cov(0, k + 1) + at[k] * at[k] * cov(0, 0))) / m;
  (void)n;
}

nlohmann::json vectorOrNull(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nlohmann::json());
  return a;
}

}  // namespace

ExpectedErrors expectedErrors(const Arm& arm, const std::vector<Eigen::VectorXd>& poses, const RestNoise& noise,
                              bool payload) {
  const int n = arm.dof(), count = static_cast<int>(poses.size());
  const Arm plant = plannedPlant(arm);
  Eigen::MatrixXd torques(count, n);
  for (int p = 0; p < count; ++p) {
    Eigen::VectorXd g(n);
    plant.rigid->gravity(poses[p], g);
    torques.row(p) = g.transpose();
  }
  ExpectedErrors e;
  e.stiffness.resize(n);
  e.offset.resize(n);
  const double largest = torques.cwiseAbs().maxCoeff();
  for (int j = 0; j < n; ++j) springErrors(torques.col(j), arm.drives.stiffness[j], noise, e.stiffness[j], e.offset[j], largest);
  if (payload) payloadErrors(arm, poses, noise, e);
  return e;
}

nlohmann::json ExpectedErrors::toJson() const {
  return {{"stiffness", vectorOrNull(stiffness)},
          {"offset", vectorOrNull(offset)},
          {"payload_mass", std::isfinite(payload_mass) ? nlohmann::json(payload_mass) : nlohmann::json()},
          {"payload_at", vectorOrNull(payload_at)}};
}

}  // namespace ejtune
