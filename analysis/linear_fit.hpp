// Ordinary least squares with honest uncertainty: y = X p + e, e independent with one unknown
// variance σ². The estimate is the minimum-norm solution through the SVD of X with its columns
// scaled to unit length (so that units do not decide the rank), the covariance σ̂² (XᵀX)⁺ with
// σ̂² = ‖y − X p̂‖² / (rows − rank), and a parameter is *identifiable* when its unit vector has no
// component in X's null space: no change of the data tells it apart from a change of the others.
#pragma once

#include <vector>

#include <Eigen/Dense>

namespace ejtune {

struct LinearFit {
  Eigen::VectorXd estimate;      ///< p̂, one entry per column of X
  Eigen::MatrixXd covariance;    ///< σ̂² (XᵀX)⁺ (columns × columns)
  std::vector<bool> identifiable;  ///< per parameter: outside X's null space
  Eigen::VectorXd residual;      ///< y − X p̂ (rows)
  Eigen::VectorXd singular_values;  ///< of X with unit columns, largest first
  double sigma = 0.0;            ///< σ̂; 0 when no degree of freedom is left
  int rank = 0;
  int dof = 0;                   ///< rows − rank: the degrees of freedom of σ̂

  double standardError(int i) const;
  /// Largest over smallest singular value of X with unit columns (∞ when rank deficient).
  double conditionNumber() const;
};

/// Fits y = X p. Throws std::invalid_argument when the sizes disagree or X has no rows.
LinearFit fitLinear(const Eigen::MatrixXd& X, const Eigen::VectorXd& y);

/// The 0.975 quantile of Student's t with `dof` degrees of freedom: p̂ ± t·se is the two-sided
/// 95 % interval of a parameter of a least-squares fit with Gaussian noise. dof ≥ 1.
double studentT975(int dof);

/// Relative singular-value threshold below which X (unit columns) counts as rank deficient:
/// columns collinear to 1e-10 are collinear for data whose noise is above 1e-10 of its scale,
/// which any measured data is.
inline constexpr double kRankTolerance = 1e-10;

}  // namespace ejtune
