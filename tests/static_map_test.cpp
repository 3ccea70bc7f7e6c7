// The infinite-dwell iteration map (SPEC §4). Oracles: a hand-written fixed-point iteration on the
// spec's equilibrium equation with its own planar gravity, the spec's Jacobian formula, finite
// differences, the rigid-arm scheme as K → ∞, and the full simulator with a long dwell and spring
// damping.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "controller/iterative_controller.hpp"
#include "analysis/check.hpp"
#include "analysis/simulator.hpp"
#include "analysis/static_map.hpp"
#include "analysis/static_map_gain.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Planar gravity written per link from the centre-of-mass heights (SPEC §1), independently of
// model/planar_arm.cpp: y_j = Σ_{i<j} l_i sin φ_i + a_j sin φ_j + b_j cos φ_j, U = g0 Σ m_j y_j,
// ∂φ_i/∂q_k = [i ≥ k].
struct HandArm {
  std::vector<double> l, m, a, b;
  double g0 = 9.81;

  int n() const { return static_cast<int>(l.size()); }
  VectorXd phi(const VectorXd& q) const {
    VectorXd p(n());
    double s = 0.0;
    for (int i = 0; i < n(); ++i) p[i] = (s += q[i]);
    return p;
  }
  VectorXd g(const VectorXd& q) const {
    const VectorXd p = phi(q);
    VectorXd out = VectorXd::Zero(n());
    for (int k = 0; k < n(); ++k)
      for (int j = 0; j < n(); ++j) {
        double dy = 0.0;
        for (int i = k; i < j; ++i) dy += l[i] * std::cos(p[i]);
        if (j >= k) dy += a[j] * std::cos(p[j]) - b[j] * std::sin(p[j]);
        out[k] += g0 * m[j] * dy;
      }
    return out;
  }
  MatrixXd G(const VectorXd& q) const {
    const VectorXd p = phi(q);
    MatrixXd out = MatrixXd::Zero(n(), n());
    for (int k = 0; k < n(); ++k)
      for (int c = 0; c < n(); ++c) {
        const int top = std::max(k, c);
        for (int j = 0; j < n(); ++j) {
          double ddy = 0.0;
          for (int i = top; i < j; ++i) ddy -= l[i] * std::sin(p[i]);
          if (j >= top) ddy -= a[j] * std::sin(p[j]) + b[j] * std::cos(p[j]);
          out(k, c) += g0 * m[j] * ddy;
        }
      }
    return out;
  }
};

HandArm seedHand() { return {{1, 1, 1}, {10, 7.5, 5}, {0.5, 0.5, 0.5}, {0, 0, 0}}; }

// An arm no other test uses: two unequal links with off-axis centres of mass.
HandArm unseenHand() { return {{0.8, 0.6}, {4.0, 2.5}, {0.35, 0.3}, {0.05, -0.04}}; }

Arm toArm(const HandArm& h, const VectorXd& K) {
  std::vector<PlanarLink> links;
  for (int i = 0; i < h.n(); ++i) links.push_back({h.l[i], h.m[i], h.a[i], h.b[i], h.m[i] * h.l[i] * h.l[i] / 12});
  return makePlanarArm("hand", links, h.g0, K, VectorXd::Ones(h.n()));
}

Arm seedArm(const VectorXd& K) {
  return loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/arms/seed-3r.yaml").withStiffness(K);
}

IterativeGains gainsOf(const VectorXd& kp, double beta) { return {kp, VectorXd::Constant(kp.size(), 150.0), beta}; }

// The spec's Jacobian J = G (G + K_P'(I + K⁻¹G))⁻¹ (I + K_P' K⁻¹), K_P' = K_P/β, literally.
MatrixXd specJacobian(const MatrixXd& G, const VectorXd& K, const VectorXd& kp, double beta) {
  const int n = static_cast<int>(K.size());
  const MatrixXd I = MatrixXd::Identity(n, n);
  const MatrixXd Kp = (kp / beta).asDiagonal(), Kinv = K.cwiseInverse().asDiagonal();
  return G * (G + Kp * (I + Kinv * G)).inverse() * (I + Kp * Kinv);
}

double spectralRadius(const MatrixXd& J) { return J.eigenvalues().cwiseAbs().maxCoeff(); }

struct HandStep {
  VectorXd q, u, theta_d;
};

// Iteration i by hand: Newton on the spec's equation g(q) + K_P'(q + K⁻¹g(q) − θ_d) = u with its
// (non-symmetric) Jacobian G + K_P'(I + K⁻¹G), then the controller's update law (SPEC §2).
std::vector<HandStep> handSequence(const HandArm& h, const VectorXd& K, const VectorXd& kp, double beta,
                                   const VectorXd& q0, const VectorXd& qd, int count) {
  const int n = h.n();
  const VectorXd kpp = kp / beta;
  VectorXd u = VectorXd::Zero(n), theta_d = qd, q = q0;
  std::vector<HandStep> out;
  for (int i = 0; i < count; ++i) {
    for (int k = 0; k < 200; ++k) {
      const VectorXd g = h.g(q);
      const VectorXd F = g + kpp.cwiseProduct(q + g.cwiseQuotient(K) - theta_d) - u;
      const MatrixXd J = h.G(q) + kpp.asDiagonal() * (MatrixXd::Identity(n, n) + K.cwiseInverse().asDiagonal() * h.G(q));
      VectorXd dq = -J.fullPivLu().solve(F);
      if (dq.lpNorm<Eigen::Infinity>() > 0.5) dq *= 0.5 / dq.lpNorm<Eigen::Infinity>();
      q += dq;
      if (dq.lpNorm<Eigen::Infinity>() < 1e-14) break;
    }
    const VectorXd theta = q + h.g(q).cwiseQuotient(K);
    u = u + kpp.cwiseProduct(theta_d - theta);
    theta_d = theta + qd - q;
    out.push_back({q, u, theta_d});
  }
  return out;
}

const VectorXd kMedium = Eigen::Vector3d(2100, 4500, 1500);
const VectorXd kHigh = Eigen::Vector3d(14210, 29800, 13500);
const VectorXd kQd = Eigen::Vector3d(M_PI / 4, 0, M_PI / 2);
const VectorXd kQ0 = Eigen::Vector3d(-M_PI / 2, 0, 0);

TEST(StaticMap, RhoLocalMatchesTheSpecFormulaForTheSeedCases) {
  const HandArm h = seedHand();
  const VectorXd kp_medium = VectorXd::Constant(3, 200), kp_high = Eigen::Vector3d(600, 500, 400);
  const double medium = spectralRadius(specJacobian(h.G(kQd), kMedium, kp_medium, 0.3));
  const double high = spectralRadius(specJacobian(h.G(kQd), kHigh, kp_high, 0.47));
  EXPECT_NEAR(rhoLocal(seedArm(kMedium), gainsOf(kp_medium, 0.3), kQd), medium, 1e-12);
  EXPECT_NEAR(rhoLocal(seedArm(kHigh), gainsOf(kp_high, 0.47), kQd), high, 1e-12);
  EXPECT_NEAR(medium, 0.863, 5e-4);  // the number
  EXPECT_NEAR(high, 0.27, 5e-3);     // SPEC §4
  // The unseen arm too, with uneven gains.
  const HandArm u = unseenHand();
  const VectorXd K(Eigen::Vector2d(900, 400)), kp(Eigen::Vector2d(150, 90)), qd(Eigen::Vector2d(0.3, -0.7));
  EXPECT_NEAR(rhoLocal(toArm(u, K), gainsOf(kp, 0.4), qd), spectralRadius(specJacobian(u.G(qd), K, kp, 0.4)), 1e-12);
  const MatrixXd J = mapJacobian(toArm(u, K), gainsOf(kp, 0.4), qd);
  EXPECT_LT((J - specJacobian(u.G(qd), K, kp, 0.4)).norm(), 1e-12 * J.norm());
}

TEST(StaticMap, JacobianFormulaMatchesFiniteDifferencesOfTheMap) {
  // The map u ↦ u': rest point for θ_ref = q_d + K⁻¹u and u, then the update law.
  for (int which = 0; which < 2; ++which) {
    const HandArm h = which == 0 ? seedHand() : unseenHand();
    const VectorXd K = which == 0 ? kMedium : VectorXd(Eigen::Vector2d(900, 400));
    const VectorXd kp = which == 0 ? VectorXd::Constant(3, 200) : VectorXd(Eigen::Vector2d(150, 90));
    const double beta = which == 0 ? 0.3 : 0.4;
    const VectorXd qd = which == 0 ? kQd : VectorXd(Eigen::Vector2d(0.3, -0.7));
    const Arm arm = toArm(h, K);
    const IterativeGains gains = gainsOf(kp, beta);
    const int n = h.n();
    auto map = [&](const VectorXd& u) {
      const VectorXd theta_ref = qd + u.cwiseQuotient(K);
      const IterationEquilibrium e = solveIterationEquilibrium(arm, gains, theta_ref, u, qd, NAN);
      EXPECT_TRUE(e.converged);
      return VectorXd(u + (kp / beta).cwiseProduct(theta_ref - e.theta));
    };
    const VectorXd u_star = h.g(qd);  // the fixed point u = g(q_d)
    EXPECT_LT((map(u_star) - u_star).norm(), 1e-9);
    MatrixXd fd(n, n);
    const double step = 1e-3;
    for (int j = 0; j < n; ++j) {
      VectorXd e = VectorXd::Zero(n);
      e[j] = step;
      fd.col(j) = (map(u_star + e) - map(u_star - e)) / (2 * step);
    }
    EXPECT_LT((fd - specJacobian(h.G(qd), K, kp, beta)).lpNorm<Eigen::Infinity>(), 1e-6) << "arm " << which;
  }
}

TEST(StaticMap, SequenceEqualsAHandWrittenFixedPointIteration) {
  struct Case {
    HandArm h;
    VectorXd K, kp, q0, qd;
    double beta;
  };
  const std::vector<Case> cases = {
      {seedHand(), kMedium, VectorXd::Constant(3, 200), kQ0, kQd, 0.3},
      {seedHand(), kHigh, Eigen::Vector3d(600, 500, 400), kQ0, Eigen::Vector3d(0, 0, 0), 0.47},
      {unseenHand(), Eigen::Vector2d(900, 400), Eigen::Vector2d(150, 90), Eigen::Vector2d(-1.2, 0.4),
       Eigen::Vector2d(0.3, -0.7), 0.4}};
  for (const Case& c : cases) {
    StaticMapOptions options;
    options.tolerance = 0.0;  // run them all
    options.stop_at_fixed_point = false;
    options.max_iterations = 12;
    const StaticSequence s = iterateStaticMap(toArm(c.h, c.K), gainsOf(c.kp, c.beta), c.q0, c.qd, NAN, options);
    const std::vector<HandStep> hand = handSequence(c.h, c.K, c.kp, c.beta, c.q0, c.qd, 12);
    ASSERT_EQ(s.iterations.size(), hand.size());
    for (size_t i = 0; i < hand.size(); ++i) {
      EXPECT_LT((s.iterations[i].q - hand[i].q).lpNorm<Eigen::Infinity>(), 1e-10) << i;
      EXPECT_LT((s.iterations[i].u - hand[i].u).lpNorm<Eigen::Infinity>(), 1e-8) << i;
      EXPECT_LT((s.iterations[i].theta_d - hand[i].theta_d).lpNorm<Eigen::Infinity>(), 1e-10) << i;
      EXPECT_NEAR(s.iterations[i].error, (c.qd - hand[i].q).norm(), 1e-10);
      // At a true rest point the update law learns exactly the gravity torque there.
      EXPECT_LT((hand[i].u - c.h.g(hand[i].q)).lpNorm<Eigen::Infinity>(), 1e-8);
    }
  }
}

TEST(StaticMap, RhoLocalIsTheAsymptoticErrorRatio) {
  // The hand-written iteration's error ratio deep in the tail, against rhoLocal.
  const HandArm h = seedHand();
  for (int which = 0; which < 2; ++which) {
    const VectorXd K = which == 0 ? kMedium : kHigh;
    const VectorXd kp = which == 0 ? VectorXd::Constant(3, 200) : VectorXd(Eigen::Vector3d(600, 500, 400));
    const double beta = which == 0 ? 0.3 : 0.47;
    const int count = which == 0 ? 120 : 14;
    const std::vector<HandStep> hand = handSequence(h, K, kp, beta, kQ0, kQd, count);
    const double e1 = (kQd - hand[count - 2].q).norm(), e2 = (kQd - hand[count - 1].q).norm();
    ASSERT_GT(e2, 1e-11);  // still above the solver's resolution
    ASSERT_LT(e2, 1e-5);   // deep enough for the linearization
    EXPECT_NEAR(e2 / e1, rhoLocal(seedArm(K), gainsOf(kp, beta), kQd), 2e-4) << which;

    StaticMapOptions options;
    options.tolerance = 0.0;
    options.max_iterations = count;
    const StaticSequence s = iterateStaticMap(seedArm(K), gainsOf(kp, beta), kQ0, kQd, NAN, options);
    ASSERT_TRUE(s.observed_ratio.has_value());
    EXPECT_NEAR(*s.observed_ratio, s.rho_local, 2e-4);
  }
}

// Issue 25: --iterations 1e9 --tol 1e-300 kept 10^9 iterations (12 GB in two minutes, then out of
// memory). A sequence at its rounding floor stops there, and no more than kMaxStaticIterations are asked for.
TEST(StaticMap, AtItsRoundingFloorTheSequenceStopsInsteadOfRepeatingItself) {
  StaticMapOptions options;
  options.tolerance = 1e-300;
  options.max_iterations = kMaxStaticIterations;
  const StaticSequence s =
      iterateStaticMap(seedArm(kHigh), gainsOf(Eigen::Vector3d(600, 500, 400), 0.47), kQd, kQd, NAN, options);
  EXPECT_FALSE(s.converged);
  EXPECT_FALSE(s.diverged);
  EXPECT_LT(s.iterations.size(), 100u);  // about 30 to reach the floor
  EXPECT_NE(s.stop_reason.find("at its fixed point to rounding"), std::string::npos) << s.stop_reason;
  EXPECT_LT(s.iterations.back().error, 1e-12);

  CheckOptions check;
  check.static_map.max_iterations = kMaxStaticIterations;
  EXPECT_FALSE(check.problem().has_value());
  check.static_map.max_iterations = kMaxStaticIterations + 1;
  ASSERT_TRUE(check.problem().has_value());
  EXPECT_EQ(check.problem()->flag, "iterations");
  EXPECT_NE(check.problem()->message.find("at most 10000"), std::string::npos) << check.problem()->message;
}

TEST(StaticMap, StiffJointsReduceToTheRigidArmScheme) {
  // Rigid scheme: g(q_i) = K_P'(q_d − q_i) + u_{i−1}, u_i = g(q_i) (K → ∞: θ = q, θ_d = q_d).
  const HandArm h = seedHand();
  const VectorXd kp = Eigen::Vector3d(600, 500, 400);
  const double beta = 0.47;
  const VectorXd kpp = kp / beta;
  std::vector<VectorXd> rigid;
  VectorXd u = VectorXd::Zero(3), q = kQ0;
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 100; ++k) q -= (h.G(q) + MatrixXd(kpp.asDiagonal())).lu().solve(h.g(q) + kpp.cwiseProduct(q - kQd) - u);
    u = h.g(q);
    rigid.push_back(q);
  }
  const double rigid_rho = spectralRadius(h.G(kQd) * (h.G(kQd) + MatrixXd(kpp.asDiagonal())).inverse());
  double previous_gap = INFINITY;
  for (double scale : {1e4, 1e6, 1e8}) {
    const VectorXd K = VectorXd::Constant(3, scale);
    StaticMapOptions options;
    options.tolerance = 0.0;
    options.max_iterations = 6;
    const StaticSequence s = iterateStaticMap(seedArm(K), gainsOf(kp, beta), kQ0, kQd, NAN, options);
    double gap = 0.0;
    for (int i = 0; i < 6; ++i) gap = std::max(gap, (s.iterations[i].q - rigid[i]).lpNorm<Eigen::Infinity>());
    EXPECT_LT(gap, 0.05 * previous_gap + 1e-12) << scale;  // shrinks like 1/K
    previous_gap = gap;
    EXPECT_NEAR(s.rho_local, rigid_rho, 1e3 / scale) << scale;  // also ∝ 1/K
  }
  EXPECT_LT(previous_gap, 1e-5);
}

TEST(StaticMap, SequenceEqualsALongDwellSimulationWithSpringDamping) {
  // Each iteration lasts 20 s and the springs are damped, so it truly settles before the update.
  struct Case {
    Arm arm;
    VectorXd kp, q0, qd;
    double beta;
    int updates;
    DriveModel model;
  };
  Arm medium = seedArm(kMedium);
  medium.drives.damping = VectorXd::Constant(3, 60.0);
  medium.drives.link_friction = VectorXd::Constant(3, 20.0);
  Arm unseen = toArm(unseenHand(), Eigen::Vector2d(900, 400));
  unseen.drives.damping = VectorXd::Constant(2, 15.0);
  unseen.drives.link_friction = VectorXd::Constant(2, 5.0);
  const std::vector<Case> cases = {
      {medium, VectorXd::Constant(3, 200), kQ0, kQd, 0.3, 4, DriveModel::reduced},
      {unseen, Eigen::Vector2d(150, 90), Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(0.3, -0.7), 0.4, 3,
       DriveModel::complete}};
  for (const Case& c : cases) {
    const IterativeGains gains = gainsOf(c.kp, c.beta);
    const ElasticJointPlant plant(c.arm, c.model);
    IterativeController controller(gains, c.qd);
    SimulationOptions options;
    options.trigger.period = 20.0;
    options.duration = 20.0 * c.updates + 1.0;
    const SimulationResult run = simulate(plant, controller, plant.restingState(c.q0), c.qd, options);
    ASSERT_FALSE(run.diverged);
    ASSERT_EQ(static_cast<int>(run.updates.size()), c.updates);

    StaticMapOptions map_options;
    map_options.tolerance = 0.0;
    map_options.max_iterations = c.updates;
    const StaticSequence s = iterateStaticMap(c.arm, gains, c.q0, c.qd, NAN, map_options);
    for (int i = 0; i < c.updates; ++i) {
      EXPECT_LT((s.iterations[i].q - run.updates[i].q).lpNorm<Eigen::Infinity>(), 1e-6) << i;
      EXPECT_LT((s.iterations[i].theta - run.updates[i].theta).lpNorm<Eigen::Infinity>(), 1e-6) << i;
      EXPECT_LT((s.iterations[i].u - run.updates[i].u).lpNorm<Eigen::Infinity>(), 1e-6) << i;
      EXPECT_LT((s.iterations[i].theta_d - run.updates[i].theta_d).lpNorm<Eigen::Infinity>(), 1e-6) << i;
    }
  }
}

// One link, uniform, 1 m, 10 kg: U = m g0 (l/2) sin q, g = 49.05 cos q, α = 49.05.
Arm pendulum(double stiffness) {
  return makePlanarArm("pendulum", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12.0}}, 9.81, VectorXd::Constant(1, stiffness),
                       VectorXd::Ones(1));
}

TEST(StaticMap, SoftSeriesStiffnessAdmitsSeveralRestPoints) {
  const double mga = 49.05;
  // K_s = 20·3/23 ≈ 2.6 ≪ α: W(q) = 49.05 sin q + ½ K_s q² has minima near −π/2 + 2πk for several k.
  const Arm arm = pendulum(20.0);
  const IterativeGains gains = gainsOf(VectorXd::Constant(1, 3.0), 1.0);
  const double ks = 20.0 * 3.0 / 23.0;
  EquilibriumOptions options;
  options.uniqueness_starts = 16;
  const IterationEquilibrium e =
      solveIterationEquilibrium(arm, gains, VectorXd::Zero(1), VectorXd::Zero(1), VectorXd::Constant(1, -1.0), mga, options);
  ASSERT_TRUE(e.converged);
  EXPECT_FALSE(e.unique_proven);
  ASSERT_TRUE(e.other_found);
  for (double q : {e.q[0], e.other_q[0]}) {
    EXPECT_NEAR(mga * std::cos(q) + ks * q, 0.0, 1e-9) << q;  // stationary
    EXPECT_GT(-mga * std::sin(q) + ks, 0.0) << q;             // a minimum
  }
  EXPECT_GT(std::abs(e.q[0] - e.other_q[0]), 1.0);
  EXPECT_TRUE(e.stable);

  // K_s = 2000·400/2400 ≈ 333 > α: strictly convex, one rest point, proven.
  const IterationEquilibrium stiff = solveIterationEquilibrium(pendulum(2000.0), gainsOf(VectorXd::Constant(1, 200.0), 0.5),
                                                               VectorXd::Zero(1), VectorXd::Zero(1), VectorXd::Zero(1), mga);
  EXPECT_TRUE(stiff.unique_proven);
  EXPECT_FALSE(stiff.other_found);
  EXPECT_NEAR(mga * std::cos(stiff.q[0]) + (2000.0 * 400.0 / 2400.0) * stiff.q[0], 0.0, 1e-9);
}

TEST(StaticMap, NewtonStartedOnAnUnstableRestPointEndsAtAStableOne) {
  // r = π/2, K_s ≈ 6.7 < 49.05: q = π/2 (straight up) is stationary but a maximum of W.
  const Arm arm = pendulum(20.0);
  const IterativeGains gains = gainsOf(VectorXd::Constant(1, 10.0), 1.0);
  const double ks = 20.0 * 10.0 / 30.0;
  const IterationEquilibrium e = solveIterationEquilibrium(arm, gains, VectorXd::Constant(1, M_PI / 2), VectorXd::Zero(1),
                                                           VectorXd::Constant(1, M_PI / 2), NAN);
  ASSERT_TRUE(e.converged);
  EXPECT_TRUE(e.stable);
  EXPECT_GT(std::abs(e.q[0] - M_PI / 2), 0.1);
  EXPECT_NEAR(49.05 * std::cos(e.q[0]) + ks * (e.q[0] - M_PI / 2), 0.0, 1e-9);
  EXPECT_NEAR(e.hessian_min_eigenvalue, -49.05 * std::sin(e.q[0]) + ks, 1e-9);
}

TEST(StaticMap, GlobalGainEstimateAgainstADenseGridAndTheSeriesBound) {
  const HandArm h = seedHand();
  const double alpha = 339.4365;
  for (int which = 0; which < 2; ++which) {
    const VectorXd K = which == 0 ? kMedium : kHigh;
    const VectorXd kp = which == 0 ? VectorXd::Constant(3, 200) : VectorXd(Eigen::Vector3d(600, 500, 400));
    const double beta = which == 0 ? 0.3 : 0.47;
    const VectorXd kpp = kp / beta;
    const VectorXd ks = (K.cwiseProduct(kpp)).cwiseQuotient(K + kpp);
    // Gain at q by hand: spectral radius of G(G + K_s)⁻¹ from the general eigen solver.
    auto gain = [&](const VectorXd& q) {
      const MatrixXd G = h.G(q);
      return spectralRadius(G * (G + MatrixXd(ks.asDiagonal())).inverse());
    };
    double grid = 0.0;
    const int m = 40;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < m; ++k)
          grid = std::max(grid, gain(Eigen::Vector3d(-M_PI + 2 * M_PI * i / m, -M_PI + 2 * M_PI * j / m,
                                                     -M_PI + 2 * M_PI * k / m)));
    const GlobalGainResult r = estimateGlobalGain(seedArm(K), gainsOf(kp, beta), alpha);
    EXPECT_GE(r.estimate, grid - 1e-9) << which;
    EXPECT_LE(r.estimate, grid * 1.01) << which;
    EXPECT_NEAR(gain(r.argmax), r.estimate, 1e-9);
    EXPECT_GE(r.estimate, rhoLocal(seedArm(K), gainsOf(kp, beta), kQd) - 1e-12);  // a sup over the domain
    const double a = alpha / ks.minCoeff();
    EXPECT_NEAR(r.series_ratio, a, 1e-12);
    EXPECT_NEAR(r.series_bound, a < 1 ? a / (1 - a) : INFINITY, 1e-12);
    if (r.contractsProven()) {
      EXPECT_LE(r.estimate, r.series_bound);  // the proof must dominate
    }
  }
}

}  // namespace
}  // namespace ejtune
