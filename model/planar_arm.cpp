#include "model/planar_arm.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>

namespace ejtune {

namespace {

// Absolute link angles φ_i = q_1 + … + q_i.
VecN absoluteAngles(const ConstVecRef& q) {
  VecN phi(q.size());
  double sum = 0.0;
  for (int i = 0; i < q.size(); ++i) phi[i] = (sum += q[i]);
  return phi;
}

// z × r for a planar vector r: the velocity of a point at r from a joint per unit joint rate.
Eigen::Vector2d perp(const Eigen::Vector2d& r) { return {-r.y(), r.x()}; }

}  // namespace

PlanarArm::PlanarArm(std::vector<PlanarLink> links, double gravity, std::vector<double> rotor_mass)
    : links_(std::move(links)), rotor_mass_(std::move(rotor_mass)), gravity_(gravity) {
  const int n = dof();
  if (rotor_mass_.empty()) rotor_mass_.assign(n, 0.0);
  moment_sin_.setZero(n);
  moment_cos_.setZero(n);
  for (int j = 0; j < n; ++j) {
    double distal_mass = 0.0;  // everything that rides beyond joint j+1, i.e. at or after o_{j+1}
    for (int i = j + 1; i < n; ++i) distal_mass += links_[i].mass + rotor_mass_[i];
    moment_sin_[j] = gravity_ * (links_[j].mass * links_[j].com_along + links_[j].length * distal_mass);
    moment_cos_[j] = gravity_ * links_[j].mass * links_[j].com_across;
  }
}

double PlanarArm::potential(const ConstVecRef& q) const {
  const VecN phi = absoluteAngles(q);
  double U = 0.0;
  for (int j = 0; j < dof(); ++j)
    U += moment_sin_[j] * std::sin(phi[j]) + moment_cos_[j] * std::cos(phi[j]);
  return U;
}

void PlanarArm::gravity(const ConstVecRef& q, VecRef g) const {
  const VecN phi = absoluteAngles(q);
  double tail = 0.0;  // Σ_{j≥k}, accumulated from the tip
  for (int k = dof() - 1; k >= 0; --k) {
    tail += moment_sin_[k] * std::cos(phi[k]) - moment_cos_[k] * std::sin(phi[k]);
    g[k] = tail;
  }
}

void PlanarArm::gravityJacobian(const ConstVecRef& q, MatRef G) const {
  const VecN phi = absoluteAngles(q);
  double tail = 0.0;  // −Σ_{j≥k} g0 (A_j sin φ_j + C_j cos φ_j)
  for (int k = dof() - 1; k >= 0; --k) {
    tail -= moment_sin_[k] * std::sin(phi[k]) + moment_cos_[k] * std::cos(phi[k]);
    // G_km = tail(max(k, m)): row and column k beyond the diagonal repeat the later diagonals.
    G(k, k) = tail;
    for (int m = k + 1; m < dof(); ++m) G(k, m) = G(m, k) = G(m, m);
  }
}

// Rounding. Everything is computed in round-to-nearest and then widened by a bound on the
// accumulated error, so that the ranges hold for the exact functions:
//  - φ_j's interval ends are sums of j+1 doubles: |error| ≤ γ_{j+1} Σ|terms| (Higham, recursive
//    summation), and 4(j+1)·DBL_EPSILON·Σ|terms| exceeds γ_{j+1} (DBL_EPSILON = 2u).
//  - s at an interval end is gA·sin + gC·cos with sin, cos within 1 ulp (glibc), two products
//    and a sum: |error| ≤ 4u(|gA| + |gC|) + O(u²) < 4·DBL_EPSILON·(|gA| + |gC|).
//  - Whether a crest (φ = π/2 − δ + 2kπ) lies in [a, b] is decided on rounded numbers. A wrong
//    "inside" gives ±R, which only loosens; a wrong "outside" means the crest is within ~1e-12 of
//    an end, where s differs from ±R by ≤ R·(1e-12)²/2, far below the margin above.
void PlanarArm::gravityTermBounds(const ConstVecRef& lower, const ConstVecRef& upper,
                                  VecRef s_lower, VecRef s_upper) const {
  constexpr double two_pi = 2.0 * std::numbers::pi;
  // Is some point c + 2kπ inside [a, b]?
  const auto containsCrest = [&](double a, double b, double c) {
    return c + two_pi * std::ceil((a - c) / two_pi) <= b;
  };
  double phi_lower = 0.0, phi_upper = 0.0, magnitude = 0.0;
  for (int j = 0; j < dof(); ++j) {
    phi_lower += lower[j];
    phi_upper += upper[j];
    magnitude += std::max(std::abs(lower[j]), std::abs(upper[j]));
    const double widen = 4.0 * (j + 1) * DBL_EPSILON * magnitude;
    const double a = phi_lower - widen, b = phi_upper + widen;
    const double gA = moment_sin_[j], gC = moment_cos_[j];
    // s = R sin(φ + δ): crest (+R) at φ = π/2 − δ, trough (−R) at φ = −π/2 − δ.
    const double R = std::hypot(gA, gC), delta = std::atan2(gC, gA);
    double lo, hi;
    if (b - a >= two_pi) {
      lo = -R, hi = R;
    } else {
      const double sa = gA * std::sin(a) + gC * std::cos(a);
      const double sb = gA * std::sin(b) + gC * std::cos(b);
      lo = std::min(sa, sb), hi = std::max(sa, sb);
      if (containsCrest(a, b, 0.5 * std::numbers::pi - delta)) hi = R;
      if (containsCrest(a, b, -0.5 * std::numbers::pi - delta)) lo = -R;
    }
    // hypot is within 1 ulp of R, so R itself is covered by the same margin.
    const double margin = 4.0 * DBL_EPSILON * (std::abs(gA) + std::abs(gC));
    s_lower[j] = lo - margin;
    s_upper[j] = hi + margin;
  }
}

bool PlanarArm::gravityJacobianEnclosure(const ConstVecRef& lower, const ConstVecRef& upper,
                                         MatRef center, MatRef radius) const {
  const int n = dof();
  VecN s_lower(n), s_upper(n);
  gravityTermBounds(lower, upper, s_lower, s_upper);
  // ∂g/∂q_km = −Σ_{j≥max(k,m)} s_j ∈ [−Σ s_upper_j, −Σ s_lower_j]. The tail sums, the midpoint and
  // the half width each round; 4(n+2)·DBL_EPSILON·Σ|s ends| covers all of it (Higham, as above).
  double tail_lower = 0.0, tail_upper = 0.0, tail_magnitude = 0.0;
  for (int k = n - 1; k >= 0; --k) {
    tail_lower -= s_upper[k];
    tail_upper -= s_lower[k];
    tail_magnitude += std::abs(s_lower[k]) + std::abs(s_upper[k]);
    center(k, k) = 0.5 * (tail_lower + tail_upper);
    radius(k, k) = 0.5 * (tail_upper - tail_lower) + 4.0 * (n + 2) * DBL_EPSILON * tail_magnitude;
    for (int m = k + 1; m < n; ++m) {
      center(k, m) = center(m, k) = center(m, m);
      radius(k, m) = radius(m, k) = radius(m, m);
    }
  }
  return true;
}

void PlanarArm::massMatrix(const ConstVecRef& q, MatRef M) const {
  const int n = dof();
  const VecN phi = absoluteAngles(q);
  M.setZero();
  Eigen::Matrix<Eigen::Vector2d, kMaxDof, 1> joint;  // o_i
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    joint[i] = o;
    o += links_[i].length * Eigen::Vector2d(std::cos(phi[i]), std::sin(phi[i]));
  }
  for (int i = 0; i < n; ++i) {
    const PlanarLink& L = links_[i];
    const Eigen::Vector2d e(std::cos(phi[i]), std::sin(phi[i]));
    const Eigen::Vector2d com = joint[i] + L.com_along * e + L.com_across * perp(e);
    // Link i: translational m J_vᵀJ_v with J_v column k = z × (com − o_k), k ≤ i; rotational
    // I 1_{≤i}1_{≤i}ᵀ since the link's angular rate is φ̇_i = q̇_1 + … + q̇_i.
    for (int k = 0; k <= i; ++k) {
      const Eigen::Vector2d jk = perp(com - joint[k]);
      for (int m = 0; m <= k; ++m) {
        const double value = L.mass * jk.dot(perp(com - joint[m])) + L.inertia;
        M(k, m) += value;
      }
    }
    // Rotor mass at joint i: a point mass moved by joints k < i.
    if (rotor_mass_[i] != 0.0) {
      for (int k = 0; k < i; ++k) {
        const Eigen::Vector2d jk = perp(joint[i] - joint[k]);
        for (int m = 0; m <= k; ++m) M(k, m) += rotor_mass_[i] * jk.dot(perp(joint[i] - joint[m]));
      }
    }
  }
  for (int k = 0; k < n; ++k)
    for (int m = k + 1; m < n; ++m) M(k, m) = M(m, k);
}

void PlanarArm::coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const {
  // Newton–Euler projection: c = Σ_bodies m Jᵀ (J̇ q̇). For a point p carried by the chain the
  // velocity-product acceleration is −Σ_{j<i} l_j φ̇_j² e(φ_j) − φ̇_i² (p − o_i); the angular
  // acceleration of a planar link has no velocity-product part, so inertias add nothing here.
  const int n = dof();
  const VecN phi = absoluteAngles(q);
  const VecN phidot = absoluteAngles(qdot);
  c.setZero();
  Eigen::Matrix<Eigen::Vector2d, kMaxDof, 1> joint;
  Eigen::Matrix<Eigen::Vector2d, kMaxDof, 1> joint_accel;  // velocity-product acceleration of o_i
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    joint[i] = o;
    joint_accel[i] = a;
    const Eigen::Vector2d e(std::cos(phi[i]), std::sin(phi[i]));
    o += links_[i].length * e;
    a -= links_[i].length * phidot[i] * phidot[i] * e;
  }
  for (int i = 0; i < n; ++i) {
    const PlanarLink& L = links_[i];
    const Eigen::Vector2d e(std::cos(phi[i]), std::sin(phi[i]));
    const Eigen::Vector2d r = L.com_along * e + L.com_across * perp(e);
    const Eigen::Vector2d force = L.mass * (joint_accel[i] - phidot[i] * phidot[i] * r);
    const Eigen::Vector2d com = joint[i] + r;
    for (int k = 0; k <= i; ++k) c[k] += perp(com - joint[k]).dot(force);
    if (rotor_mass_[i] != 0.0) {
      const Eigen::Vector2d f = rotor_mass_[i] * joint_accel[i];
      for (int k = 0; k < i; ++k) c[k] += perp(joint[i] - joint[k]).dot(f);
    }
  }
}

}  // namespace ejtune
