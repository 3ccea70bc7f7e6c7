// The tuner on a case whose optimum is known in closed form (SPEC §5 tests): one link, no gravity,
// a joint so stiff (K = 10⁴ K_P'_max) that link and motor move as one inertia I + B. The closed
// loop is then the linear second-order system
//   (I + B) q̈ + K_D q̇ + K_P' (q − q_d) = 0,   ω_n = √(K_P'/(I + B)),  ζ = K_D/(2√(K_P'(I + B))),
// whose error after a step is e(t)/Δ = e^{−ζω_n t}(cos ω_d t + ζ/√(1−ζ²) sin ω_d t). Every time
// scales with 1/ω_n, so K_P' goes to its upper bound; for a band ε (relative to the step), the
// fastest entry that stays inside has its one overshoot exactly ε:
//   exp(−πζ/√(1−ζ²)) = ε  ⇒  ζ* = −ln ε / √(π² + ln²ε),
// and t* is the first time e(t)/Δ = ε. With g ≡ 0 the learned feed-forward stays zero, and the
// period is fixed beyond t*, so the updates change nothing: the tuner searches K_P' and K_D.
#include <gtest/gtest.h>

#include <cmath>

#include "tuner/tuner.hpp"

namespace ejtune {
namespace {

TEST(KnownOptimum, SecondOrderLimitOfOneStiffLink) {
  const double m = 12.0, a = 0.5, Ic = 1.0, B = 1.0, P = 100.0, K = 1e4 * P, tol = 1e-3, step = 1.0;
  const double J = Ic + m * a * a + B;  // I + B = 5
  const Arm arm = makePlanarArm("one-stiff", {PlanarLink{1.0, m, a, 0.0, Ic}}, 0.0,
                                Eigen::VectorXd::Constant(1, K), Eigen::VectorXd::Constant(1, B));

  // The closed-form optimum.
  const double eps = tol / step, L = std::log(eps);
  const double zeta_star = -L / std::sqrt(M_PI * M_PI + L * L);
  const double wn = std::sqrt(P / J), wd = wn * std::sqrt(1.0 - zeta_star * zeta_star);
  auto error = [&](double t) {
    return std::exp(-zeta_star * wn * t) *
           (std::cos(wd * t) + zeta_star / std::sqrt(1.0 - zeta_star * zeta_star) * std::sin(wd * t));
  };
  double lo = 0.0, hi = M_PI / wd;  // e falls from 1 to −ε on [0, π/ω_d]: one crossing of +ε
  for (int i = 0; i < 200; ++i) (error(0.5 * (lo + hi)) > eps ? lo : hi) = 0.5 * (lo + hi);
  const double t_star = 0.5 * (lo + hi);
  ASSERT_GT(t_star, 1.0);

  TuneOptions options;
  options.mode = TuneMode::relaxed;
  options.alpha = 1.0;  // no gravity: α plays no part in relaxed mode
  options.bounds.kp_over_beta = Range{1.0, P};
  options.bounds.kd = Range{1.0, 200.0};
  options.bounds.period = Range{3.0, 3.0};
  options.bounds.ramp = Range{0.0, 0.0};
  options.stage2_evaluations = 300;
  options.threads = 2;
  options.adversarial.rounds = 0;  // the known optimum is the one scenario's (other steps have others)
  const Scenario scenario{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, step), "test"};
  const TuneResult result = tune(arm, {scenario}, {}, options);

  ASSERT_TRUE(result.verification);
  const ScenarioOutcome& outcome = result.verification->outcomes.at(0);
  ASSERT_TRUE(outcome.converged);
  const double t = *outcome.convergence_time;
  const double kp_over_beta = result.gains.gains.kp[0] / result.gains.gains.beta;
  const double zeta = result.gains.gains.kd[0] / (2.0 * std::sqrt(kp_over_beta * J));
  // Within a few percent of the optimum, and not below it (beyond the simulator's sampling).
  EXPECT_LT(t, 1.03 * t_star) << "t* = " << t_star << " s, ζ* = " << zeta_star << "; tuned ζ = " << zeta;
  EXPECT_GT(t, 0.995 * t_star);
  EXPECT_GT(kp_over_beta, 0.97 * P);
  EXPECT_NEAR(zeta, zeta_star, 0.03 * zeta_star);
}

}  // namespace
}  // namespace ejtune
