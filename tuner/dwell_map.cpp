#include "tuner/dwell_map.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace ejtune {

namespace {

// e^F through a diagonal similarity D⁻¹FD (Parlett–Reinsch balancing, powers of 2, so exact):
// e^F = D e^{D⁻¹FD} D⁻¹. The closed loop of a light link on a stiff joint has ‖A‖₁ ~ k/m ~ 10⁶
// while its rates are ~10³; balancing brings the norm near the latter, which saves the scaling
// and squaring ~10 squarings and the rounding they amplify.
Eigen::MatrixXd balancedExp(Eigen::MatrixXd F) {
  const Eigen::Index m = F.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(m);
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool converged = true;
    for (Eigen::Index i = 0; i < m; ++i) {
      double column = F.col(i).cwiseAbs().sum() - std::abs(F(i, i));
      double row = F.row(i).cwiseAbs().sum() - std::abs(F(i, i));
      if (column == 0.0 || row == 0.0) continue;
      const double before = column + row;
      double f = 1.0;
      while (column < 0.5 * row) column *= 4.0, row *= 0.25, f *= 2.0;
      while (column >= 2.0 * row) column *= 0.25, row *= 4.0, f *= 0.5;
      if (column + row < 0.95 * before) {
        converged = false;
        d[i] *= f;
        F.row(i) /= f;
        F.col(i) *= f;
      }
    }
    if (converged) break;
  }
  return d.asDiagonal() * F.exp() * d.cwiseInverse().asDiagonal();
}

}  // namespace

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
    // Phase 1, t ∈ [0, S'] with S' = min(S, T). Van Loan: exp of [[A, B, 0, 0, 0], [0, 0, I, 0, 0],
    // [0, 0, 0, I, 0], [0, 0, 0, 0, I], 0] over S' holds Φ = e^{AS'} and, in its top block row,
    // Γ_k = ∫_0^{S'} e^{A(S'−t)} B t^k/k! dt, k = 0..3. With s(t) e = (6/S²)(t²/2) e − (12/S³)(t³/6) e:
    //   ξ(S') = Φ ξ0 + Γ_0 c + ((6/S²) Γ_2 − (12/S³) Γ_3) e.
    Eigen::MatrixXd F = Eigen::MatrixXd::Zero(8 * n, 8 * n);
    F.topLeftCorner(4 * n, 4 * n) = A;
    F.block(0, 4 * n, 4 * n, n) = B;
    for (int k = 0; k < 3; ++k) F.block((4 + k) * n, (5 + k) * n, n, n) = I;
    const Eigen::MatrixXd E = balancedExp(F * ramp_part).topRows(4 * n);
    Eigen::MatrixXd after_ramp(4 * n, 6 * n);
    after_ramp << E.leftCols(4 * n), E.middleCols(4 * n, n),
        (6.0 / (ramp * ramp)) * E.middleCols(6 * n, n) - (12.0 / (ramp * ramp * ramp)) * E.middleCols(7 * n, n);
    end_state = after_ramp;
    if (period > ramp_part) {
      // Phase 2, constant input c + e over T − S.
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5 * n, 5 * n);
      G.topLeftCorner(4 * n, 4 * n) = A;
      G.topRightCorner(4 * n, n) = B;
      const Eigen::MatrixXd H = balancedExp(G * (period - ramp_part));
      const Eigen::MatrixXd Phi = H.topLeftCorner(4 * n, 4 * n), Gamma = H.topRightCorner(4 * n, n);
      end_state = Phi * after_ramp;
      end_state.middleCols(4 * n, n) += Gamma;
      end_state.middleCols(5 * n, n) += Gamma;
    }
  } else {
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(5 * n, 5 * n);
    G.topLeftCorner(4 * n, 4 * n) = A;
    G.topRightCorner(4 * n, n) = B;
    const Eigen::MatrixXd H = balancedExp(G * period);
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
