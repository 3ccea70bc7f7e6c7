#include "model/planar_arm.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>

namespace ejtune {

namespace {

// z × r for a planar vector r: the velocity of a point at r from a joint per unit joint rate.
Eigen::Vector2d perp(const Eigen::Vector2d& r) { return {-r.y(), r.x()}; }

}  // namespace

struct PlanarArm::Kinematics {
  int n = 0;
  double cos_phi[kMaxDof], sin_phi[kMaxDof];  // of the absolute angles φ_i = q_1 + … + q_i
  Eigen::Vector2d joint[kMaxDof];              // o_i
  Eigen::Vector2d com_offset[kMaxDof];         // r_i: centre of mass of link i minus o_i
};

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

void PlanarArm::kinematics(const ConstVecRef& q, Kinematics& k) const {
  k.n = dof();
  double phi = 0.0;
  Eigen::Vector2d o = Eigen::Vector2d::Zero();
  for (int i = 0; i < k.n; ++i) {
    phi += q[i];
    k.cos_phi[i] = std::cos(phi);
    k.sin_phi[i] = std::sin(phi);
    const Eigen::Vector2d e(k.cos_phi[i], k.sin_phi[i]);
    k.joint[i] = o;
    k.com_offset[i] = links_[i].com_along * e + links_[i].com_across * perp(e);
    o += links_[i].length * e;
  }
}

double PlanarArm::potential(const ConstVecRef& q) const {
  double U = 0.0, phi = 0.0;
  for (int j = 0; j < dof(); ++j) {
    phi += q[j];
    U += moment_sin_[j] * std::sin(phi) + moment_cos_[j] * std::cos(phi);
  }
  return U;
}

void PlanarArm::gravityFrom(const Kinematics& k, VecRef g) const {
  double tail = 0.0;  // Σ_{j≥i} g0 (A_j cos φ_j − C_j sin φ_j), accumulated from the tip
  for (int i = k.n - 1; i >= 0; --i) {
    tail += moment_sin_[i] * k.cos_phi[i] - moment_cos_[i] * k.sin_phi[i];
    g[i] = tail;
  }
}

void PlanarArm::gravity(const ConstVecRef& q, VecRef g) const {
  Kinematics k;
  kinematics(q, k);
  gravityFrom(k, g);
}

void PlanarArm::gravityJacobian(const ConstVecRef& q, MatRef G) const {
  double phi = 0.0;
  double partial[kMaxDof];
  for (int j = 0; j < dof(); ++j) {
    phi += q[j];
    partial[j] = moment_sin_[j] * std::sin(phi) + moment_cos_[j] * std::cos(phi);
  }
  double tail = 0.0;  // −Σ_{j≥k} g0 (A_j sin φ_j + C_j cos φ_j)
  for (int k = dof() - 1; k >= 0; --k) {
    tail -= partial[k];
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

void PlanarArm::massMatrixFrom(const Kinematics& k, MatRef M) const {
  const int n = k.n;
  M.setZero();
  for (int i = 0; i < n; ++i) {
    const PlanarLink& L = links_[i];
    const Eigen::Vector2d com = k.joint[i] + k.com_offset[i];
    // Link i: translational m J_vᵀJ_v with J_v column j = z × (com − o_j), j ≤ i; rotational
    // I 1_{≤i}1_{≤i}ᵀ since the link's angular rate is φ̇_i = q̇_1 + … + q̇_i.
    Eigen::Vector2d column[kMaxDof];
    for (int j = 0; j <= i; ++j) column[j] = perp(com - k.joint[j]);
    for (int j = 0; j <= i; ++j)
      for (int m = 0; m <= j; ++m) M(j, m) += L.mass * column[j].dot(column[m]) + L.inertia;
    // Rotor mass at joint i: a point mass moved by joints j < i.
    if (rotor_mass_[i] != 0.0) {
      for (int j = 0; j < i; ++j) column[j] = perp(k.joint[i] - k.joint[j]);
      for (int j = 0; j < i; ++j)
        for (int m = 0; m <= j; ++m) M(j, m) += rotor_mass_[i] * column[j].dot(column[m]);
    }
  }
  for (int j = 0; j < n; ++j)
    for (int m = j + 1; m < n; ++m) M(j, m) = M(m, j);
}

void PlanarArm::massMatrix(const ConstVecRef& q, MatRef M) const {
  Kinematics k;
  kinematics(q, k);
  massMatrixFrom(k, M);
}

void PlanarArm::coriolisFrom(const Kinematics& k, const ConstVecRef& qdot, VecRef c) const {
  // Newton–Euler projection: c = Σ_bodies m Jᵀ (J̇ q̇). For a point p carried by link i the
  // velocity-product acceleration is −Σ_{j<i} l_j φ̇_j² e(φ_j) − φ̇_i² (p − o_i); the angular
  // acceleration of a planar link has no velocity-product part, so inertias add nothing here.
  const int n = k.n;
  c.setZero();
  Eigen::Vector2d joint_accel = Eigen::Vector2d::Zero();  // velocity-product acceleration of o_i
  double phidot = 0.0;
  for (int i = 0; i < n; ++i) {
    phidot += qdot[i];
    const double w2 = phidot * phidot;
    const Eigen::Vector2d force = links_[i].mass * (joint_accel - w2 * k.com_offset[i]);
    const Eigen::Vector2d com = k.joint[i] + k.com_offset[i];
    for (int j = 0; j <= i; ++j) c[j] += perp(com - k.joint[j]).dot(force);
    if (rotor_mass_[i] != 0.0) {
      const Eigen::Vector2d f = rotor_mass_[i] * joint_accel;
      for (int j = 0; j < i; ++j) c[j] += perp(k.joint[i] - k.joint[j]).dot(f);
    }
    joint_accel -= links_[i].length * w2 * Eigen::Vector2d(k.cos_phi[i], k.sin_phi[i]);
  }
}

void PlanarArm::coriolis(const ConstVecRef& q, const ConstVecRef& qdot, VecRef c) const {
  Kinematics k;
  kinematics(q, k);
  coriolisFrom(k, qdot, c);
}

void PlanarArm::massMatrixAndBias(const ConstVecRef& q, const ConstVecRef& qdot, MatRef M,
                                  VecRef bias) const {
  Kinematics k;
  kinematics(q, k);
  massMatrixFrom(k, M);
  coriolisFrom(k, qdot, bias);
  VecN g(k.n);
  gravityFrom(k, g);
  bias += g;
}

}  // namespace ejtune
