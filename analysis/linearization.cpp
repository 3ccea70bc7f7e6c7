#include "analysis/linearization.hpp"

#include <cmath>
#include <limits>

namespace ejtune {

LinearizedPlant linearizePlant(const ElasticJointPlant& plant, const Eigen::VectorXd& q_desired) {
  const int n = plant.dof();
  LinearizedPlant linear;
  linear.q_desired = q_desired;
  const Eigen::VectorXd x_star = plant.restingState(q_desired);
  Eigen::VectorXd u_star(n);
  plant.rigid().gravity(q_desired, u_star);  // at rest the motor holds g(q_d)

  Eigen::VectorXd x = x_star, u = u_star, f_plus(4 * n), f_minus(4 * n);
  linear.state_jacobian.resize(4 * n, 4 * n);
  linear.input_jacobian.resize(4 * n, n);
  // Central differences: error O(h²) on smooth dynamics; h balances it against rounding.
  const double h_rel = 1e-6;
  for (int k = 0; k < 4 * n; ++k) {
    const double h = h_rel * std::max(1.0, std::abs(x_star[k]));
    x[k] = x_star[k] + h;
    plant.derivatives(x.data(), u.data(), f_plus.data());
    x[k] = x_star[k] - h;
    plant.derivatives(x.data(), u.data(), f_minus.data());
    x[k] = x_star[k];
    linear.state_jacobian.col(k) = (f_plus - f_minus) / (2.0 * h);
  }
  for (int k = 0; k < n; ++k) {
    const double h = h_rel * std::max(1.0, std::abs(u_star[k]));
    u[k] = u_star[k] + h;
    plant.derivatives(x.data(), u.data(), f_plus.data());
    u[k] = u_star[k] - h;
    plant.derivatives(x.data(), u.data(), f_minus.data());
    u[k] = u_star[k];
    linear.input_jacobian.col(k) = (f_plus - f_minus) / (2.0 * h);
  }
  return linear;
}

Eigen::MatrixXd closedLoopMatrix(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                 const Eigen::VectorXd& kd) {
  const int n = static_cast<int>(kd.size());
  Eigen::MatrixXd feedback = Eigen::MatrixXd::Zero(n, 4 * n);  // ∂u/∂x
  feedback.block(0, n, n, n).diagonal() = -kp_over_beta;
  feedback.block(0, 3 * n, n, n).diagonal() = -kd;
  return linear.state_jacobian + linear.input_jacobian * feedback;
}

double ClosedLoopModes::settlingTime(double factor) const {
  if (!(decay_rate > 0.0)) return std::numeric_limits<double>::infinity();
  return std::log(1.0 / factor) / decay_rate;
}

ClosedLoopModes closedLoopModes(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(A, /*computeEigenvectors=*/false);
  const auto& lambda = solver.eigenvalues();
  ClosedLoopModes modes;
  modes.slowest = lambda[0];
  for (int i = 1; i < lambda.size(); ++i)
    if (lambda[i].real() > modes.slowest.real()) modes.slowest = lambda[i];
  modes.decay_rate = -modes.slowest.real();
  return modes;
}

double fastestRate(const LinearizedPlant& linear) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(linear.state_jacobian, /*computeEigenvectors=*/false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace ejtune
