// Test-side references for α, written independently of analysis/alpha*: the Hessian of U body by
// body from the link data, its norm by Eigen's dense solver, dense grids, a multistart compass
// search, and the closed form of an arm with centres of mass on the link axes.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "model/arm.hpp"

namespace ejtune::test {

/// ∂²U/∂q² for U = g0 Σ_i (m_i y_{c,i} + m_{r,i} y_{o,i}), with
///   y_{c,i} = Σ_{j<i} l_j sin φ_j + a_i sin φ_i + b_i cos φ_i,   y_{o,i} = Σ_{j<i} l_j sin φ_j,
/// and ∂²(sin φ_j)/∂q_k∂q_m = −sin φ_j when k, m ≤ j (else 0), the same for cos.
inline Eigen::MatrixXd handHessian(const Arm& arm, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(arm.links.size());
  Eigen::VectorXd phi(n);
  double sum = 0.0;
  for (int j = 0; j < n; ++j) phi[j] = (sum += q[j]);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k)
    for (int m = 0; m < n; ++m) {
      const int first = std::max(k, m);
      double second = 0.0;  // ∂²/∂q_k∂q_m of Σ_i (m_i y_c,i + m_r,i y_o,i)
      for (int i = 0; i < n; ++i) {
        const PlanarLink& L = arm.links[i];
        const double body = L.mass + arm.drives.rotor_mass[i];
        for (int j = first; j < i; ++j) second -= body * arm.links[j].length * std::sin(phi[j]);
        if (i >= first) second -= L.mass * (L.com_along * std::sin(phi[i]) + L.com_across * std::cos(phi[i]));
      }
      H(k, m) = arm.gravity * second;
    }
  return H;
}

/// ‖H‖₂ by Eigen's dense symmetric solver.
inline double handNorm(const Arm& arm, const Eigen::VectorXd& q) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(handHessian(arm, q), Eigen::EigenvaluesOnly);
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

/// Centres of mass on the link axes: with every φ_j = π/2 each term of U is at its crest, and
/// ‖H‖ = λ_max(W), W_km = g0 Σ_{j≥max(k,m)} (m_j a_j + l_j Σ_{i>j} (m_i + m_r,i)).
inline double straightUpAlpha(const Arm& arm) {
  const int n = static_cast<int>(arm.links.size());
  Eigen::VectorXd moment(n);
  for (int j = 0; j < n; ++j) {
    double distal = 0.0;
    for (int i = j + 1; i < n; ++i) distal += arm.links[i].mass + arm.drives.rotor_mass[i];
    moment[j] = arm.links[j].mass * arm.links[j].com_along + arm.links[j].length * distal;
  }
  Eigen::MatrixXd W(n, n);
  for (int k = 0; k < n; ++k)
    for (int m = 0; m < n; ++m) W(k, m) = arm.gravity * moment.tail(n - std::max(k, m)).sum();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(W);
  return solver.eigenvalues().maxCoeff();
}

struct Reference {
  double value = 0.0;
  Eigen::VectorXd q;
};

/// Compass search from q (box-constrained, step halved on failure down to 1e-11 rad).
inline Reference compassSearch(const Arm& arm, Eigen::VectorXd q, const Eigen::VectorXd& lo,
                               const Eigen::VectorXd& hi) {
  double best = handNorm(arm, q);
  for (double step = 0.05; step > 1e-11;) {
    bool improved = false;
    for (int i = 0; i < q.size(); ++i)
      for (double sign : {1.0, -1.0}) {
        Eigen::VectorXd trial = q;
        trial[i] = std::clamp(q[i] + sign * step, lo[i], hi[i]);
        const double v = handNorm(arm, trial);
        if (v > best) best = v, q = trial, improved = true;
      }
    if (!improved) step *= 0.5;
  }
  return {best, q};
}

/// Random samples, then a compass search from the best `starts` of them: a lower estimate of α.
inline Reference bruteForceAlpha(const Arm& arm, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                 int samples, int starts, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Reference> pool;
  for (int k = 0; k < samples; ++k) {
    Eigen::VectorXd q(lo.size());
    for (int i = 0; i < q.size(); ++i) q[i] = lo[i] + unit(rng) * (hi[i] - lo[i]);
    pool.push_back({handNorm(arm, q), q});
  }
  std::partial_sort(pool.begin(), pool.begin() + starts, pool.end(),
                    [](const Reference& a, const Reference& b) { return a.value > b.value; });
  Reference best;
  for (int s = 0; s < starts; ++s) {
    const Reference r = compassSearch(arm, pool[s].q, lo, hi);
    if (r.value > best.value) best = r;
  }
  return best;
}

/// A random planar arm: off-axis centres of mass, rotor masses, optional random joint limits.
inline Arm randomArm(int n, std::mt19937& rng, bool limits) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<PlanarLink> links(n);
  for (auto& L : links) {
    L.length = 0.2 + 0.8 * unit(rng);
    L.mass = 0.5 + 9.5 * unit(rng);
    L.com_along = L.length * unit(rng);
    L.com_across = L.length * (0.6 * unit(rng) - 0.3);
    L.inertia = L.mass * L.length * L.length / 12.0;
  }
  Arm arm = makePlanarArm("random", links, 9.81, Eigen::VectorXd::Constant(n, 1e4), Eigen::VectorXd::Ones(n));
  for (int i = 1; i < n; ++i) arm.drives.rotor_mass[i] = 2.0 * unit(rng);
  rebuildPlanarModel(arm);
  if (limits) {
    JointLimits box{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) {
      box.lower[i] = -M_PI + 2.0 * M_PI * unit(rng);
      box.upper[i] = box.lower[i] + 0.3 + 2.2 * unit(rng);
    }
    arm.limits = box;
  }
  return arm;
}

}  // namespace ejtune::test
