#include "model/mass_matrix_check.hpp"

#include <cmath>
#include <vector>

#include "model/arm.hpp"

namespace ejtune {

namespace {

// The articulated pivots of M from the tip: M = U D Uᵀ, U unit upper triangular.
std::optional<DegenerateLink> checkPose(const RigidBodyModel& model, const Eigen::VectorXd& q) {
  const int n = model.dof();
  Eigen::MatrixXd S(n, n);
  model.massMatrix(q, S);
  const double scale = S.diagonal().cwiseAbs().maxCoeff();
  for (int j = n - 1; j >= 0; --j) {
    const double pivot = S(j, j);
    if (!std::isfinite(pivot) || !std::isfinite(scale) || !(pivot > kPivotTolerance * scale))
      return DegenerateLink{j, pivot, scale, q};
    // Eliminate joint j from the links before it: the Schur complement of S(j, j).
    S.topLeftCorner(j, j) -= S.col(j).head(j) * S.row(j).head(j) / pivot;
  }
  return std::nullopt;
}

// q = 0, then four poses spread over the box by fixed fractions of each joint's range.
std::vector<Eigen::VectorXd> poses(int n, const JointLimits* limits) {
  const double fractions[] = {0.5, 0.2, 0.8, 0.35, 0.65};  // 0.5: the middle (q = 0 without limits)
  std::vector<Eigen::VectorXd> result;
  result.push_back(Eigen::VectorXd::Zero(n));
  for (int k = 1; k < 5; ++k) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double lo = limits ? limits->lower[i] : -M_PI, hi = limits ? limits->upper[i] : M_PI;
      q[i] = lo + fractions[(k + i) % 5] * (hi - lo);
    }
    result.push_back(q);
  }
  return result;
}

}  // namespace

std::optional<DegenerateLink> degenerateLink(const RigidBodyModel& model, const JointLimits* limits) {
  for (const Eigen::VectorXd& q : poses(model.dof(), limits))
    if (auto link = checkPose(model, q)) return link;
  return std::nullopt;
}

}  // namespace ejtune
