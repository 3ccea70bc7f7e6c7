#include "analysis/alpha_objective.hpp"

#include <cmath>
#include <numbers>

#include "analysis/alpha.hpp"
#include "analysis/alpha_structure.hpp"

namespace ejtune {

namespace {

constexpr double kPi = std::numbers::pi;

// The eigenvalue of largest modulus of a symmetric H (Eigen sorts them ascending).
struct Extremal {
  double lambda;
  VecN vector;
};

Extremal extremalEigenpair(const MatN& H) {
  Eigen::SelfAdjointEigenSolver<MatN> solver(H, Eigen::ComputeEigenvectors);
  const auto& values = solver.eigenvalues();
  const int i = std::abs(values[0]) > std::abs(values[values.size() - 1]) ? 0 : int(values.size()) - 1;
  return {values[i], solver.eigenvectors().col(i)};
}

}  // namespace

Eigen::VectorXd AlphaDomain::normalize(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out(q.size());
  for (int i = 0; i < q.size(); ++i) {
    if (torus) {
      out[i] = q[i] - 2.0 * kPi * std::floor((q[i] + kPi) / (2.0 * kPi));
      if (out[i] >= kPi) out[i] -= 2.0 * kPi;  // rounding at the seam
    } else {
      out[i] = std::clamp(q[i], lower[i], upper[i]);
    }
  }
  return out;
}

AlphaDomain alphaDomain(const Arm& arm) {
  AlphaDomain d;
  const int n = arm.dof();
  if (arm.limits) {
    d.lower = arm.limits->lower;
    d.upper = arm.limits->upper;
    d.torus = false;
  } else {
    d.lower = Eigen::VectorXd::Constant(n, -kPi);
    d.upper = Eigen::VectorXd::Constant(n, kPi);
    d.torus = true;
  }
  return d;
}

AlphaObjective::AlphaObjective(const RigidBodyModel& model)
    : model_(model), planar_(dynamic_cast<const PlanarArm*>(&model)) {}

double AlphaObjective::value(const ConstVecRef& q) const {
  ++evaluations_;
  const int n = dof();
  if (planar_) {
    // H = −S(s): ‖H‖₂ = max(λ_max(S(s)), λ_max(S(−s))), each in O(N) per iteration.
    const Eigen::VectorXd& gA = planar_->gravitySineMoments();
    const Eigen::VectorXd& gC = planar_->gravityCosineMoments();
    VecN s(n);
    double phi = 0.0;
    for (int j = 0; j < n; ++j) {
      phi += q[j];
      s[j] = gA[j] * std::sin(phi) + gC[j] * std::cos(phi);
    }
    return std::max(structureLargestEigenvalue(s), structureLargestEigenvalue(-s));
  }
  MatN H(n, n);
  model_.gravityJacobian(q, H);
  Eigen::SelfAdjointEigenSolver<MatN> solver(H, Eigen::EigenvaluesOnly);
  return std::max(std::abs(solver.eigenvalues()[0]), std::abs(solver.eigenvalues()[n - 1]));
}

bool AlphaObjective::mayExceed(const ConstVecRef& q, double t) const {
  if (!planar_) {
    const bool above = value(q) > t;
    if (above) --evaluations_;  // the caller evaluates it again
    return above;
  }
  const int n = dof();
  const Eigen::VectorXd& gA = planar_->gravitySineMoments();
  const Eigen::VectorXd& gC = planar_->gravityCosineMoments();
  VecN s(n);
  double phi = 0.0;
  for (int j = 0; j < n; ++j) {
    phi += q[j];
    s[j] = gA[j] * std::sin(phi) + gC[j] * std::cos(phi);
  }
  const bool below = structureBelow(s, t) && structureBelow(-s, t);
  if (below) ++evaluations_;
  return !below;
}

double AlphaObjective::valueAndGradient(const ConstVecRef& q, VecRef gradient) const {
  ++evaluations_;
  const int n = dof();
  MatN H(n, n);
  model_.gravityJacobian(q, H);
  const Extremal e = extremalEigenpair(H);
  const double sign = e.lambda < 0 ? -1.0 : 1.0;
  if (planar_) {
    const Eigen::VectorXd& gA = planar_->gravitySineMoments();
    const Eigen::VectorXd& gC = planar_->gravityCosineMoments();
    // c_j = u_jᵀv = Σ_{i≤j} v_i; d_j = s'_j c_j²; ∂λ/∂q_l = −Σ_{j≥l} d_j.
    VecN d(n);
    double phi = 0.0, c = 0.0;
    for (int j = 0; j < n; ++j) {
      phi += q[j];
      c += e.vector[j];
      d[j] = (gA[j] * std::cos(phi) - gC[j] * std::sin(phi)) * c * c;
    }
    double tail = 0.0;
    for (int l = n - 1; l >= 0; --l) gradient[l] = -sign * (tail += d[l]);
  } else {
    // Central differences, step ~ cube root of the unit roundoff (error O(h²) ≈ 1e-10 relative).
    Eigen::VectorXd shifted = q;
    MatN Hp(n, n), Hm(n, n);
    for (int l = 0; l < n; ++l) {
      const double h = 6e-6 * std::max(1.0, std::abs(q[l]));
      shifted[l] = q[l] + h;
      model_.gravityJacobian(shifted, Hp);
      shifted[l] = q[l] - h;
      model_.gravityJacobian(shifted, Hm);
      shifted[l] = q[l];
      gradient[l] = sign * e.vector.dot((Hp - Hm) * e.vector) / (2.0 * h);
    }
    evaluations_ += 2 * n;
  }
  return std::abs(e.lambda);
}

double gravityJacobianNorm(const RigidBodyModel& model, const Eigen::VectorXd& q) {
  return AlphaObjective(model).value(q);
}

}  // namespace ejtune
