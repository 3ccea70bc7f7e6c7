// The seed report's scenarios (SPEC §7) through the full simulator, against the infinite-dwell
// iteration map (SPEC §4) computed here by a Newton solve of the equilibrium equations:
//   end of iteration i: g(q) + K_P'(q + K⁻¹g(q) − θ_{d,i−1}) = u_{i−1},  K_P' = K_P/β,
//   then u_i = g(q_i), θ_{d,i} = q_d + K⁻¹u_i,  with u_0 = 0, θ_{d,0} = q_d.
// Its Jacobian at the fixed point u* = g(q_d), taken here by differences of that map (and
// compared with the closed form J = G (G + K_P'(I + K⁻¹G))⁻¹ (I + K_P'K⁻¹) of SPEC §4), has the
// spectral radius ρ_local: the asymptotic error ratio per iteration when every iteration waits
// long enough. The seed's T = 3 s is nearly long enough for "high", so the simulated ratio must
// match; a 30 s dwell must reproduce the map's errors themselves.
//
// "Converged" is SPEC §2's strict definition: ‖q − q_d‖∞ ≤ 1e-3 from t_c on, with at least
// max(2T, 2 s) = 6 s of horizon after t_c. With it, "high" at the spec's 12 s horizon has not
// converged yet (the 4th static error is still ≈ 3.8e-3 rad at t = 12 s); the report's
// "converged in about 4 iterations" was read off a plot. So convergence is tested on a 30 s
// horizon, and "medium" (ρ_local ≈ 0.57) on 60 s.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"

namespace ejtune {
namespace {

constexpr double kPi = std::numbers::pi;

Arm seedArm(const Eigen::Vector3d& stiffness) {
  return makePlanarArm("seed", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                       9.81, stiffness, Eigen::Vector3d::Ones());
}

struct Scenario {
  Eigen::Vector3d stiffness, kp, kd;
  double beta;
  Eigen::Vector3d qd;
};
const Eigen::Vector3d kQ0(-kPi / 2, 0, 0);
const Scenario kHigh{{14210, 29800, 13500}, {600, 500, 400}, {200, 200, 200}, 0.47, {kPi / 4, 0, kPi / 2}};
const Scenario kMedium{{2100, 4500, 1500}, {200, 200, 200}, {150, 150, 150}, 0.3, {kPi / 4, 0, kPi / 2}};
const Scenario kMediumZero{{2100, 4500, 1500}, {200, 200, 200}, {150, 150, 150}, 0.3, {0, 0, 0}};
const Scenario kLowKd200{{1500, 1000, 500}, {7.5, 5, 0.75}, {200, 200, 200}, 1.0 / 400, {kPi / 4, 0, kPi / 2}};

SimulationResult simulateScenario(const Scenario& s, double duration, bool series = false, double period = 3.0) {
  const Arm arm = seedArm(s.stiffness);
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  IterativeController controller({s.kp, s.kd, s.beta}, s.qd);
  SimulationOptions options;
  options.duration = duration;
  options.trigger.kind = UpdateTrigger::Kind::timer;
  options.trigger.period = period;
  options.record_series = series;
  return simulate(plant, controller, plant.restingState(kQ0), s.qd, options);
}

// The infinite-dwell iteration map of the header comment.
class StaticMap {
 public:
  explicit StaticMap(const Scenario& s) : s_(s), arm_(seedArm(s.stiffness)), kp_(s.kp / s.beta) {}

  Eigen::VectorXd gravity(const Eigen::VectorXd& q) const {
    Eigen::VectorXd g(3);
    arm_.rigid->gravity(q, g);
    return g;
  }

  // End-of-iteration link position for the learned pair (u_{i−1}, θ_{d,i−1}).
  Eigen::VectorXd restingLinks(const Eigen::VectorXd& u_prev, const Eigen::VectorXd& theta_d) const {
    const Eigen::VectorXd& K = s_.stiffness;
    Eigen::VectorXd q = s_.qd;
    Eigen::MatrixXd G(3, 3);
    for (int iteration = 0; iteration < 100; ++iteration) {
      const Eigen::VectorXd g = gravity(q);
      const Eigen::VectorXd residual = g + kp_.cwiseProduct(q + g.cwiseQuotient(K) - theta_d) - u_prev;
      if (residual.norm() < 1e-11) return q;
      arm_.rigid->gravityJacobian(q, G);
      // ∂/∂q: G + K_P'(I + K⁻¹G)
      Eigen::MatrixXd J = G;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) J(r, c) += kp_[r] * ((r == c ? 1.0 : 0.0) + G(r, c) / K[r]);
      q -= J.lu().solve(residual);
    }
    ADD_FAILURE() << "Newton did not converge";
    return q;
  }

  // u_{i−1} ↦ u_i, with θ_{d,i−1} = q_d + K⁻¹u_{i−1} (which holds for i = 1 too, u_0 = 0).
  Eigen::VectorXd next(const Eigen::VectorXd& u_prev) const {
    return gravity(restingLinks(u_prev, s_.qd + u_prev.cwiseQuotient(s_.stiffness)));
  }

  // ‖q_d − q_i‖₂ for i = 1..count, the errors an infinitely long dwell would see.
  std::vector<double> errors(int count) const {
    std::vector<double> e;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3);
    for (int i = 0; i < count; ++i) {
      const Eigen::VectorXd q = restingLinks(u, s_.qd + u.cwiseQuotient(s_.stiffness));
      e.push_back((s_.qd - q).norm());
      u = gravity(q);
    }
    return e;
  }

  // ∂(next)/∂u at u* = g(q_d), by central differences of the map itself.
  Eigen::MatrixXd jacobianByDifferences() const {
    const Eigen::VectorXd u_star = gravity(s_.qd);
    Eigen::MatrixXd J(3, 3);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-4 * (1.0 + std::abs(u_star[k]));
      Eigen::VectorXd up = u_star, um = u_star;
      up[k] += h;
      um[k] -= h;
      J.col(k) = (next(up) - next(um)) / (2 * h);
    }
    return J;
  }

  // SPEC §4's closed form.
  Eigen::MatrixXd jacobianClosedForm() const {
    Eigen::MatrixXd G(3, 3);
    arm_.rigid->gravityJacobian(s_.qd, G);
    const Eigen::MatrixXd Kinv = s_.stiffness.cwiseInverse().asDiagonal();
    const Eigen::MatrixXd Kp = kp_.asDiagonal();
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(3, 3);
    return G * (G + Kp * (I + Kinv * G)).inverse() * (I + Kp * Kinv);
  }

  static double spectralRadius(const Eigen::MatrixXd& J) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(J).eigenvalues().cwiseAbs().maxCoeff();
  }

 private:
  Scenario s_;
  Arm arm_;
  Eigen::Vector3d kp_;
};

std::vector<double> updateErrors(const SimulationResult& r) {
  std::vector<double> e;
  for (const auto& u : r.updates) e.push_back(u.error);
  return e;
}

TEST(SimulatorSeed, InfiniteDwellJacobianMatchesTheSpecClosedForm) {
  for (const Scenario& s : {kHigh, kMedium, kMediumZero, kLowKd200}) {
    const StaticMap map(s);
    const Eigen::MatrixXd fd = map.jacobianByDifferences(), closed = map.jacobianClosedForm();
    EXPECT_LE((fd - closed).cwiseAbs().maxCoeff(), 1e-6 * (1 + closed.norm())) << "fd\n" << fd << "\nclosed\n" << closed;
  }
  // SPEC §4: for the seed's high-stiffness gains ρ_local ≈ 0.27.
  EXPECT_NEAR(StaticMap::spectralRadius(StaticMap(kHigh).jacobianByDifferences()), 0.27, 0.015);
}

TEST(SimulatorSeed, HighConvergesAtTheInfiniteDwellRate) {
  const StaticMap map(kHigh);
  const double rho = StaticMap::spectralRadius(map.jacobianByDifferences());
  const SimulationResult r = simulateScenario(kHigh, 30.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.converged);
  ASSERT_TRUE(r.convergence_time.has_value());
  EXPECT_LE(*r.convergence_time, 30.0 - 6.0);  // max(2T, 2 s) of horizon left (SPEC §2)
  // Updates at T, 2T, ... strictly inside the horizon.
  ASSERT_EQ(r.updates.size(), 9u);
  for (size_t i = 0; i < r.updates.size(); ++i) EXPECT_NEAR(r.updates[i].time, 3.0 * (i + 1), 1e-9);
  const std::vector<double> simulated = updateErrors(r);
  for (size_t i = 3; i + 1 < simulated.size(); ++i)
    EXPECT_NEAR(simulated[i + 1] / simulated[i], rho, 0.1 * rho) << "iteration " << i + 2;
  // At the fixed point the learned feed-forward is g(q_d) and θ_d = q_d + K⁻¹g(q_d) (SPEC §2).
  const Eigen::VectorXd g_d = map.gravity(kHigh.qd);
  EXPECT_LE((r.updates.back().u - g_d).cwiseAbs().maxCoeff(), 1e-3 * g_d.norm());
  EXPECT_LE((r.updates.back().theta_d - (kHigh.qd + g_d.cwiseQuotient(kHigh.stiffness))).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(SimulatorSeed, HighHasNotConvergedStrictlyBy12Seconds) {
  const std::vector<double> fixed_point = StaticMap(kHigh).errors(4);
  ASSERT_GT(fixed_point[3], 1e-3 * std::sqrt(3.0)) << "the 4th iteration still misses the tolerance";
  const SimulationResult r = simulateScenario(kHigh, 12.0);
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.diverged);
  EXPECT_GT(r.final_error, 1e-3);
  EXPECT_LT(r.final_error, 1e-2);
}

// With a dwell long enough for every transient to die out (T = 30 s), each simulated iteration
// must end exactly where the static map says, and the errors shrink at ρ_local.
TEST(SimulatorSeed, LongDwellFollowsTheStaticMap) {
  for (const Scenario& s : {kHigh, kMedium}) {
    const StaticMap map(s);
    const double rho = StaticMap::spectralRadius(map.jacobianByDifferences());
    const SimulationResult r = simulateScenario(s, 151.0, false, 30.0);
    ASSERT_EQ(r.updates.size(), 5u);
    const std::vector<double> simulated = updateErrors(r), fixed_point = map.errors(5);
    for (size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(simulated[i], fixed_point[i], 1e-3 * fixed_point[i]) << "update " << i + 1;
    EXPECT_NEAR(simulated[4] / simulated[3], rho, 0.03 * rho);
  }
}

// "medium" with T = 3 s contracts faster (≈ 0.57 per iteration) than its infinite-dwell rate
// ρ_local ≈ 0.86: a finite dwell is a different map, and here a better one. Still, 30 s (9
// updates) is not enough for the strict definition; 60 s is.
TEST(SimulatorSeed, MediumConvergesWithEnoughHorizon) {
  const SimulationResult r = simulateScenario(kMedium, 60.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(*r.convergence_time, 60.0 - 6.0);
  EXPECT_LT(r.final_error, 1e-4);
  const Eigen::VectorXd g_d = StaticMap(kMedium).gravity(kMedium.qd);
  EXPECT_LE((r.updates.back().u - g_d).cwiseAbs().maxCoeff(), 1e-2 * g_d.norm());
}

TEST(SimulatorSeed, MediumZeroConverges) {
  const SimulationResult r = simulateScenario(kMediumZero, 30.0);
  ASSERT_FALSE(r.diverged);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(*r.convergence_time, 24.0);
  EXPECT_LT(r.final_error, 1e-4);
  const Eigen::VectorXd g_d = StaticMap(kMediumZero).gravity(kMediumZero.qd);
  EXPECT_LE((r.updates.back().u - g_d).cwiseAbs().maxCoeff(), 1e-2 * g_d.norm());
}

// The report saw no convergence and an oscillating θ: with K_D = 200 the motor loop
// (K_P' = 3000, 2000, 300 against B = 1) is barely damped, so a 3 s iteration ends mid-swing.
TEST(SimulatorSeed, LowKd200DoesNotConverge) {
  const SimulationResult r = simulateScenario(kLowKd200, 30.0, true);
  EXPECT_FALSE(r.diverged);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.final_error, 1e-2);
  // θ still swings in the last iteration.
  double late_speed = 0.0;
  for (size_t k = 0; k < r.series.time.size(); ++k)
    if (r.series.time[k] > 27.0) late_speed = std::max(late_speed, r.series.state[k].tail(3).cwiseAbs().maxCoeff());
  EXPECT_GT(late_speed, 0.05);
}

}  // namespace
}  // namespace ejtune
