#include "tuner/dwell_map.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace ejtune {

Eigen::MatrixXd dwellIterationMap(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, double period, double ramp) {
  const int n = static_cast<int>(kd.size());
  const Eigen::MatrixXd A = closedLoopMatrix(linear, kp_over_beta, kd);
  const Eigen::MatrixXd& B = linear.input_jacobian;
  const Eigen::MatrixXd KP = kp_over_beta.asDiagonal();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // The state at the end of the iteration as a linear function of the iteration's data
  // [ξ0 (4N), c (N), e (N)] with the input K_P' v + w = c + s(t) e, c = K_P' a + w, e = K_P'(d − a).
  Eigen::MatrixXd end_state(4 * n, 6 * n);  // ξ(T) = end_state · [ξ0; c; e]
  const double ramp_part = ramp > 0.0 ? std::min(ramp, period) : 0.0;
  if (ramp_part > 0.0) {
    // Phase 1, t ∈ [0, S'] with S' = min(S, T): augmented state [ξ, c, z0, z1, z2, z3], z_k = e t^k/k!,
    // s(t) e = (6/S²) z2 − (12/S³) z3.
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(9 * n, 9 * n);
    F.topLeftCorner(4 * n, 4 * n) = A;
    F.block(0, 4 * n, 4 * n, n) = B;
    F.block(0, 7 * n, 4 * n, n) = (6.0 / (ramp * ramp)) * B;
    F.block(0, 8 * n, 4 * n, n) = (-12.0 / (ramp * ramp * ramp)) * B;
    F.block(6 * n, 5 * n, n, n) = I;  // ż1 = z0
    F.block(7 * n, 6 * n, n, n) = I;  // ż2 = z1
    F.block(8 * n, 7 * n, n, n) = I;  // ż3 = z2
    const Eigen::MatrixXd E = (F * ramp_part).exp();
    // ξ(S') from [ξ0, c, e] (z1 = z2 = z3 = 0 at t = 0, z0 = e).
    Eigen::MatrixXd after_ramp(4 * n, 6 * n);
    after_ramp << E.topLeftCorner(4 * n, 4 * n), E.block(0, 4 * n, 4 * n, n), E.block(0, 5 * n, 4 * n, n);
    end_state = after_ramp;
    if (period > ramp_part) {
      // Phase 2, constant input c + e over T − S.
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5 * n, 5 * n);
      G.topLeftCorner(4 * n, 4 * n) = A;
      G.topRightCorner(4 * n, n) = B;
      const Eigen::MatrixXd H = (G * (period - ramp_part)).exp();
      const Eigen::MatrixXd Phi = H.topLeftCorner(4 * n, 4 * n), Gamma = H.topRightCorner(4 * n, n);
      end_state = Phi * after_ramp;
      end_state.middleCols(4 * n, n) += Gamma;
      end_state.middleCols(5 * n, n) += Gamma;
    }
  } else {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5 * n, 5 * n);
    G.topLeftCorner(4 * n, 4 * n) = A;
    G.topRightCorner(4 * n, n) = B;
    const Eigen::MatrixXd H = (G * period).exp();
    end_state << H.topLeftCorner(4 * n, 4 * n), H.topRightCorner(4 * n, n), H.topRightCorner(4 * n, n);
  }

  // [ξ0; c; e] from z = [ξ, w, d]: c = K_P' ξ_θ + w, e = K_P'(d − ξ_θ).
  Eigen::MatrixXd data = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  data.topLeftCorner(4 * n, 4 * n).setIdentity();
  data.block(4 * n, n, n, n) = KP;
  data.block(4 * n, 4 * n, n, n) = I;
  data.block(5 * n, n, n, n) = -KP;
  data.block(5 * n, 5 * n, n, n) = KP;
  const Eigen::MatrixXd xi_end = end_state * data;  // ξ(T) from z

  Eigen::MatrixXd M(6 * n, 6 * n);
  M.topRows(4 * n) = xi_end;
  M.middleRows(4 * n, n) = -KP * xi_end.middleRows(n, n);  // w⁺ = w + K_P'(d − ξ_θ(T))
  M.block(4 * n, 4 * n, n, n) += I;
  M.block(4 * n, 5 * n, n, n) += KP;
  M.bottomRows(n) = xi_end.middleRows(n, n) - xi_end.topRows(n);  // d⁺ = ξ_θ(T) − ξ_q(T)
  return M;
}

double dwellSpectralRadius(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                           const Eigen::VectorXd& kd, double period, double ramp) {
  const Eigen::MatrixXd M = dwellIterationMap(linear, kp_over_beta, kd, period, ramp);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(M, false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace ejtune
