// Least squares with identifiability and covariance (analysis/linear_fit.hpp).
#include "analysis/linear_fit.hpp"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ejtune {

double LinearFit::standardError(int i) const { return std::sqrt(std::max(0.0, covariance(i, i))); }

double LinearFit::conditionNumber() const {
  if (singular_values.size() == 0 || rank < singular_values.size()) return std::numeric_limits<double>::infinity();
  return singular_values[0] / singular_values[singular_values.size() - 1];
}

LinearFit fitLinear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) {
  if (X.rows() == 0 || X.rows() != y.size()) throw std::invalid_argument("fitLinear: X and y must have the same rows");
  const long p = X.cols();
  // Columns scaled to unit length; a zero column stays zero (and is unidentifiable).
  Eigen::VectorXd scale = X.colwise().norm().transpose();
  for (long i = 0; i < p; ++i)
    if (scale[i] == 0.0) scale[i] = 1.0;
  const Eigen::MatrixXd scaled = X * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinU | Eigen::ComputeFullV);
  LinearFit fit;
  fit.singular_values = svd.singularValues();
  const double largest = fit.singular_values.size() ? fit.singular_values[0] : 0.0;
  while (fit.rank < fit.singular_values.size() && fit.singular_values[fit.rank] > kRankTolerance * largest) ++fit.rank;
  // p̂ = D⁻¹ V S⁺ Uᵀ y, (XᵀX)⁺ = D⁻¹ V S⁺² Vᵀ D⁻¹ on the first `rank` directions.
  const Eigen::MatrixXd V = svd.matrixV().leftCols(fit.rank);
  const Eigen::VectorXd inverse = fit.singular_values.head(fit.rank).cwiseInverse();
  const Eigen::VectorXd coefficients = inverse.asDiagonal() * (svd.matrixU().leftCols(fit.rank).transpose() * y);
  fit.estimate = scale.cwiseInverse().asDiagonal() * (V * coefficients);
  fit.residual = y - X * fit.estimate;
  fit.dof = static_cast<int>(X.rows()) - fit.rank;
  fit.sigma = fit.dof > 0 ? std::sqrt(fit.residual.squaredNorm() / fit.dof) : 0.0;
  const Eigen::MatrixXd root = scale.cwiseInverse().asDiagonal() * V * inverse.asDiagonal();
  fit.covariance = fit.sigma * fit.sigma * root * root.transpose();
  // Identifiable: e_i ⟂ null space, i.e. the row of the null-space basis at i vanishes. At full
  // rank there is no null space and no row is taken: the basis is then an empty matrix whose data
  // pointer is null, and null.row(i) for i > 0 offsets that null pointer (undefined behaviour,
  // which clang's UBSan reports: rest_log_fuzzer stopped on its first seed log).
  const Eigen::MatrixXd null = svd.matrixV().rightCols(p - fit.rank);
  const bool full_rank = fit.rank == p;
  for (long i = 0; i < p; ++i)
    fit.identifiable.push_back(X.col(i).squaredNorm() > 0.0 && (full_rank || null.row(i).norm() < 1e-6));
  return fit;
}

double studentT975(int dof) {
  if (dof < 1) throw std::invalid_argument("studentT975: needs at least one degree of freedom");
  return boost::math::quantile(boost::math::students_t(static_cast<double>(dof)), 0.975);
}

}  // namespace ejtune
