#include "analysis/sampled_loop.hpp"

#include <cmath>
#include <limits>
#include <unsupported/Eigen/MatrixFunctions>

namespace ejtune {

namespace {

bool stableAt(const LinearizedPlant& linear, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd, Sampling s) {
  return sampledSpectralRadius(linear, kp, kd, s) < 1.0;
}

// The lowest stable rate: halve from a stable rate until unstable, then bisect on log(rate).
void findMinRate(const LinearizedPlant& linear, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd,
                 const Sampling& sampling, SampledStability& out) {
  Sampling s = sampling;
  double stable_rate = sampling.rate;
  while (!stableAt(linear, kp, kd, s)) {  // unstable here: look upwards first
    if (s.rate >= kMaxRate) return;
    s.rate = std::min(kMaxRate, 4.0 * s.rate);
    stable_rate = s.rate;
  }
  double unstable_rate = stable_rate;
  for (s.rate = stable_rate / 2.0; ; s.rate /= 2.0) {
    if (s.rate < 1.0) {
      out.min_rate = 1.0;
      out.min_rate_below_range = true;
      return;
    }
    if (!stableAt(linear, kp, kd, s)) { unstable_rate = s.rate; break; }
    stable_rate = s.rate;
  }
  for (int i = 0; i < 30 && stable_rate / unstable_rate > 1.0 + 1e-4; ++i) {
    s.rate = std::sqrt(stable_rate * unstable_rate);
    (stableAt(linear, kp, kd, s) ? stable_rate : unstable_rate) = s.rate;
  }
  out.min_rate = stable_rate;
}

// The largest stable delay: double from 0 until unstable (or the cap), then bisect on the integer.
void findMaxDelay(const LinearizedPlant& linear, const Eigen::VectorXd& kp, const Eigen::VectorXd& kd,
                  const Sampling& sampling, SampledStability& out) {
  Sampling s = sampling;
  s.delay = 0;
  if (!stableAt(linear, kp, kd, s)) return;
  int stable = 0, unstable = -1;
  for (int d = 1; ; d = std::min(2 * d, kMaxDelay)) {
    s.delay = d;
    if (!stableAt(linear, kp, kd, s)) { unstable = d; break; }
    stable = d;
    if (d == kMaxDelay) {
      out.max_delay = kMaxDelay;
      out.max_delay_at_cap = true;
      return;
    }
  }
  while (unstable - stable > 1) {
    s.delay = (stable + unstable) / 2;
    (stableAt(linear, kp, kd, s) ? stable : unstable) = s.delay;
  }
  out.max_delay = stable;
}

}  // namespace

// [A_d, B_d] from the exponential of the augmented matrix [[A, B], [0, 0]] Δt (scaling and
// squaring with Padé in Eigen's MatrixFunctions).
HeldPlant zeroOrderHold(const LinearizedPlant& linear, double dt) {
  const Eigen::MatrixXd& A = linear.state_jacobian;
  const Eigen::MatrixXd& B = linear.input_jacobian;
  const Eigen::Index m = A.rows(), n = B.cols();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(m + n, m + n);
  augmented.topLeftCorner(m, m) = A * dt;
  augmented.topRightCorner(m, n) = B * dt;
  const Eigen::MatrixXd e = augmented.exp();
  return {e.topLeftCorner(m, m), e.topRightCorner(m, n), dt};
}

double spectralRadius(const Eigen::MatrixXd& phi) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(phi, /*computeEigenvectors=*/false);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

Eigen::MatrixXd sampledLoopMatrix(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, const Sampling& sampling) {
  return sampledLoopMatrix(zeroOrderHold(linear, sampling.period()), kp_over_beta, kd, sampling);
}

Eigen::MatrixXd sampledLoopMatrix(const HeldPlant& held, const Eigen::VectorXd& kp_over_beta,
                                  const Eigen::VectorXd& kd, const Sampling& sampling) {
  const int n = static_cast<int>(kd.size()), d = sampling.delay;
  const double dt = held.dt, a = sampling.filterGain();
  const bool filtered = a < 1.0;
  const Eigen::MatrixXd& Ad = held.Ad;
  const Eigen::MatrixXd& Bd = held.Bd;
  // Blocks of z: x (4n), θ_{k−1} (n), ŵ_{k−1} (n, with a filter), u_{k−1} … u_{k−d} (d·n).
  const int ix = 0, itheta = 4 * n, iw = 5 * n, iu = filtered ? 6 * n : 5 * n, m = iu + d * n;
  // ŵ_k = W z and u_k = F z.
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(n, m), F = Eigen::MatrixXd::Zero(n, m);
  W.block(0, ix + n, n, n).diagonal().setConstant(a / dt);  // θ_k = x's θ block
  W.block(0, itheta, n, n).diagonal().setConstant(-a / dt);
  if (filtered) W.block(0, iw, n, n).diagonal().setConstant(1.0 - a);
  F.block(0, ix + n, n, n).diagonal() = -kp_over_beta;
  F -= kd.asDiagonal() * W;

  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(m, m);
  phi.block(ix, ix, 4 * n, 4 * n) = Ad;
  if (d == 0) phi.middleRows(ix, 4 * n) += Bd * F;  // the command of this sample, applied now
  else phi.block(ix, iu + (d - 1) * n, 4 * n, n) = Bd;  // u_{k−d}
  phi.block(itheta, ix + n, n, n).setIdentity();  // θ_{k−1} ← θ_k
  if (filtered) phi.middleRows(iw, n) = W;        // ŵ_{k−1} ← ŵ_k
  if (d > 0) {
    phi.middleRows(iu, n) = F;  // u_{k−1} ← u_k
    for (int j = 1; j < d; ++j) phi.block(iu + j * n, iu + (j - 1) * n, n, n).setIdentity();
  }
  return phi;
}

double sampledSpectralRadius(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                             const Eigen::VectorXd& kd, const Sampling& sampling) {
  return spectralRadius(sampledLoopMatrix(linear, kp_over_beta, kd, sampling));
}

double SampledStability::settleTime() const {
  if (!stable || !(rho > 0.0)) return stable ? 0.0 : std::numeric_limits<double>::infinity();
  return std::log(50.0) / (-std::log(rho) * rate);
}

SampledStability analyseSampledLoop(const LinearizedPlant& linear, const Eigen::VectorXd& kp_over_beta,
                                    const Eigen::VectorXd& kd, const Sampling& sampling) {
  SampledStability out;
  out.rate = sampling.rate;
  out.delay = sampling.delay;
  out.rho = sampledSpectralRadius(linear, kp_over_beta, kd, sampling);
  out.stable = out.rho < 1.0;
  findMinRate(linear, kp_over_beta, kd, sampling, out);
  findMaxDelay(linear, kp_over_beta, kd, sampling, out);
  return out;
}

}  // namespace ejtune
