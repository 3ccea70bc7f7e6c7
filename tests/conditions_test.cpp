// Conditions (a)–(d), γ_max, the β interval and ρ_bound (SPEC §4). Every expected number is derived
// here by hand from the conditions' statements or the seed report's proof, not read off the code.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/conditions.hpp"

namespace ejtune {
namespace {

// α of the seed arm (SPEC §1): attained straight up, where ∂g/∂q_km = −g0 Σ_{j≥max(k,m)} A_j with
// A_j = m_j l_j/2 + l_j Σ_{i>j} m_i = 17.5, 8.75, 2.5 kg m (uniform links 10, 7.5, 5 kg of 1 m).
double seedAlpha() {
  const double g0 = 9.81, A1 = 17.5, A2 = 8.75, A3 = 2.5;
  Eigen::Matrix3d G;
  G << A1 + A2 + A3, A2 + A3, A3,  //
      A2 + A3, A2 + A3, A3,        //
      A3, A3, A3;
  G *= -g0;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(G).eigenvalues().cwiseAbs().maxCoeff();
}

IterativeGains gains(Eigen::Vector3d kp, double beta) {
  return {kp, Eigen::Vector3d::Constant(150.0), beta};
}

TEST(Conditions, SeedAlphaMatchesTheSpec) { EXPECT_NEAR(seedAlpha(), 339.44, 0.005); }

TEST(Conditions, RhoBoundIsTheNonzeroEigenvalueOfTheSeedContractionMatrix) {
  // Seed eq. (17): (‖e_i‖, ‖Δθ_d,i‖) ≤ 1/(γ − 1 − γβ) [[γβ, γβ], [1, 1]] (‖e_{i−1}‖, ‖Δθ_d,i−1‖).
  for (double gamma : {2.5, 5.0, 12.0, 35.0, 80.0}) {
    for (double fraction : {0.05, 0.3, 0.6, 0.95}) {
      const double beta = fraction * betaMax(gamma);
      Eigen::Matrix2d P;
      P << gamma * beta, gamma * beta, 1.0, 1.0;
      P /= gamma - 1.0 - gamma * beta;
      const double radius = P.eigenvalues().cwiseAbs().maxCoeff();
      EXPECT_NEAR(rhoBoundFormula(gamma, beta), radius, 1e-12 * radius) << gamma << " " << beta;
      EXPECT_LT(rhoBoundFormula(gamma, beta), 1.0);  // (d) ⇒ contraction
    }
    // At β = (γ − 2)/(2γ): γβ + 1 = γ/2 = γ − 1 − γβ, so the formula is exactly 1.
    EXPECT_NEAR(rhoBoundFormula(gamma, (gamma - 2.0) / (2.0 * gamma)), 1.0, 1e-12);
  }
  EXPECT_TRUE(std::isinf(rhoBoundFormula(3.0, 0.9)));  // γ − 1 − γβ = −0.7: no bound
}

TEST(Conditions, SeedMediumViolatesABAndDButNotC) {
  // SPEC §7 "medium": K = 2100, 4500, 1500, K_P = 200, β = 0.3, γ = 5.
  const double alpha = seedAlpha();
  ConditionOptions options;
  options.gamma = 5.0;
  const ConditionsResult r = checkConditions(Eigen::Vector3d(2100, 4500, 1500),
                                             gains(Eigen::Vector3d::Constant(200), 0.3), alpha, options);
  EXPECT_FALSE(r.conditions[0].holds);  // 1500 > 5α = 1697.2 fails
  EXPECT_DOUBLE_EQ(r.conditions[0].lhs, 1500.0);
  EXPECT_NEAR(r.conditions[0].rhs, 5.0 * alpha, 1e-9);
  EXPECT_FALSE(r.conditions[1].holds);  // 200 > α fails
  EXPECT_TRUE(r.conditions[2].holds);   // 5 > 2
  EXPECT_FALSE(r.conditions[3].holds);  // β = 0.3 is not < (5 − 2)/10 = 0.3
  EXPECT_NEAR(r.conditions[3].rhs, 0.3, 1e-15);
  EXPECT_FALSE(r.all_hold);
  EXPECT_NEAR(r.gamma_max, 4.419, 5e-4);
  EXPECT_NEAR(r.gamma_max, 1500.0 / alpha, 1e-12);
  const double gm = 1500.0 / alpha;
  EXPECT_NEAR(r.beta_max, (gm - 2.0) / (2.0 * gm), 1e-12);  // ≈ 0.2737
  EXPECT_NEAR(r.beta_max, 0.2737, 1e-4);
  EXPECT_TRUE(r.feasible);
  EXPECT_DOUBLE_EQ(r.rho_bound, 1.0);  // no guarantee
  EXPECT_FALSE(r.guarantee);
  EXPECT_NEAR(r.rho_formula, 1.0, 1e-12);  // (1.5 + 1)/(5 − 1 − 1.5)
  EXPECT_FALSE(r.iterations_bound.has_value());
  for (int i : {0, 1, 3}) {
    EXPECT_FALSE(r.conditions[i].why.empty());
    EXPECT_FALSE(r.conditions[i].fix.empty());
    EXPECT_LE(r.conditions[i].margin, 0.0);
  }
  EXPECT_GT(r.conditions[2].margin, 0.0);
}

TEST(Conditions, SeedHighHoldsWithTheSeedsNumbers) {
  // SPEC §7 "high": K = 14210, 29800, 13500, K_P = 600, 500, 400, β = 0.47, γ = 35.
  const double alpha = seedAlpha();
  ConditionOptions options;
  options.gamma = 35.0;
  const ConditionsResult r =
      checkConditions(Eigen::Vector3d(14210, 29800, 13500), gains(Eigen::Vector3d(600, 500, 400), 0.47), alpha, options);
  EXPECT_TRUE(r.all_hold);
  EXPECT_TRUE(r.guarantee);
  const double rho = (35.0 * 0.47 + 1.0) / (35.0 - 1.0 - 35.0 * 0.47);  // 17.45/17.55
  EXPECT_NEAR(r.rho_bound, rho, 1e-12);
  EXPECT_NEAR(r.rho_bound, 0.994, 5e-4);  // SPEC §4
  EXPECT_NEAR(r.gamma_max, 13500.0 / alpha, 1e-12);
  EXPECT_NEAR(r.beta_max_at_gamma, 33.0 / 70.0, 1e-15);
  // ⌈ln 10⁻³ / ln ρ⌉ iterations bring the error measure down by 10⁻³.
  ASSERT_TRUE(r.iterations_bound.has_value());
  const long n = *r.iterations_bound;
  EXPECT_LE(std::pow(rho, n), 1e-3);
  EXPECT_GT(std::pow(rho, n - 1), 1e-3);
}

TEST(Conditions, BestGammaIsJustBelowGammaMaxAndMinimizesRhoBound) {
  const double alpha = seedAlpha();
  const Eigen::Vector3d K(14210, 29800, 13500);
  const IterativeGains g = gains(Eigen::Vector3d(600, 500, 400), 0.47);
  const ConditionsResult best = checkConditions(K, g, alpha);
  EXPECT_FALSE(best.gamma_given);
  EXPECT_LT(best.gamma, 13500.0 / alpha);
  EXPECT_GT(best.gamma, 13500.0 / alpha * (1.0 - 1e-5));
  EXPECT_TRUE(best.all_hold);
  // dρ/dγ = −1/(γ − 1 − γβ)² < 0: the best γ gives a smaller bound than the seed's γ = 35.
  ConditionOptions seed_gamma;
  seed_gamma.gamma = 35.0;
  EXPECT_LT(best.rho_bound, checkConditions(K, g, alpha, seed_gamma).rho_bound);
  for (double gamma : {3.0, 10.0, 30.0, 39.0})
    EXPECT_LE(best.rho_bound, rhoBoundFormula(gamma, 0.47) + 1e-15);
}

TEST(Conditions, SoftJointsAreInfeasibleAndTheStiffnessScaleFixesIt) {
  // SPEC §7 "low": λ_min(K) = 500 ≤ 2α = 678.9: no γ satisfies (a) and (c).
  const double alpha = seedAlpha();
  const Eigen::Vector3d K(1500, 1000, 500);
  const IterativeGains g = gains(Eigen::Vector3d::Constant(500), 0.1);
  const ConditionsResult r = checkConditions(K, g, alpha);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.all_hold);
  EXPECT_FALSE(r.why.empty());
  EXPECT_NEAR(r.min_stiffness_scale, 2.0 * alpha / 500.0, 1e-12);
  EXPECT_FALSE(checkConditions(K * (0.999 * r.min_stiffness_scale), g, alpha).feasible);
  EXPECT_TRUE(checkConditions(K * (1.001 * r.min_stiffness_scale), g, alpha).feasible);
  // Keeping β = 0.1 needs γ > 2/(1 − 0.2) = 2.5, i.e. λ_min(K) > 2.5α: all four then hold.
  EXPECT_FALSE(checkConditions(K * (0.999 * 2.5 * alpha / 500.0), g, alpha).all_hold);
  EXPECT_TRUE(checkConditions(K * (1.001 * 2.5 * alpha / 500.0), g, alpha).all_hold);
}

TEST(Conditions, MinimumKpFixesConditionB) {
  const double alpha = seedAlpha();
  const Eigen::Vector3d K(14210, 29800, 13500), kp(300, 250, 200);
  const ConditionsResult r = checkConditions(K, gains(kp, 0.3), alpha);
  EXPECT_FALSE(r.conditions[1].holds);
  EXPECT_NEAR(r.min_kp, alpha, 1e-12);
  EXPECT_NEAR(r.min_kp_scale, alpha / 200.0, 1e-12);
  EXPECT_FALSE(checkConditions(K, gains(kp * (0.999 * r.min_kp_scale), 0.3), alpha).conditions[1].holds);
  EXPECT_TRUE(checkConditions(K, gains(kp * (1.001 * r.min_kp_scale), 0.3), alpha).all_hold);
}

TEST(Conditions, NoGuaranteeWhenTheFormulaIsBelowOneButAConditionFails) {
  // γ = 20, β = 0.1: the formula gives (2 + 1)/(20 − 1 − 2) = 3/17, but K_P < α breaks (b).
  const double alpha = seedAlpha();
  ConditionOptions options;
  options.gamma = 20.0;
  const ConditionsResult r =
      checkConditions(Eigen::Vector3d(14210, 29800, 13500), gains(Eigen::Vector3d::Constant(100), 0.1), alpha, options);
  EXPECT_NEAR(r.rho_formula, 3.0 / 17.0, 1e-12);
  EXPECT_FALSE(r.conditions[1].holds);
  EXPECT_FALSE(r.guarantee);
  EXPECT_DOUBLE_EQ(r.rho_bound, 1.0);
  // And a negative denominator: β beyond (γ − 1)/γ.
  options.gamma = 3.0;
  const ConditionsResult flipped =
      checkConditions(Eigen::Vector3d(14210, 29800, 13500), gains(Eigen::Vector3d::Constant(400), 0.9), alpha, options);
  EXPECT_TRUE(std::isinf(flipped.rho_formula));
  EXPECT_DOUBLE_EQ(flipped.rho_bound, 1.0);
  EXPECT_TRUE(flipped.toJson()["rho_formula"].is_null());
}

TEST(Conditions, MarginsAgreeWithHolds) {
  const double alpha = seedAlpha();
  for (double beta : {0.01, 0.2, 0.4, 0.6})
    for (double gamma : {1.5, 2.5, 10.0, 40.0, 45.0}) {
      ConditionOptions options;
      options.gamma = gamma;
      const ConditionsResult r =
          checkConditions(Eigen::Vector3d(14210, 29800, 13500), gains(Eigen::Vector3d(600, 500, 400), beta), alpha, options);
      // Hand evaluation of each statement.
      const bool a = 13500.0 > gamma * alpha, b = 400.0 > alpha, c = gamma > 2.0,
                 d = beta > 0.0 && beta < (gamma - 2.0) / (2.0 * gamma);
      EXPECT_EQ(r.conditions[0].holds, a);
      EXPECT_EQ(r.conditions[1].holds, b);
      EXPECT_EQ(r.conditions[2].holds, c);
      EXPECT_EQ(r.conditions[3].holds, d) << beta << " " << gamma;
      EXPECT_EQ(r.all_hold, a && b && c && d);
      for (const Condition& k : r.conditions) EXPECT_EQ(k.holds, k.margin > 0.0);
    }
}

TEST(Conditions, JsonHasTheSpecKeys) {
  ConditionOptions options;
  options.gamma = 5.0;
  const nlohmann::json j = checkConditions(Eigen::Vector3d(2100, 4500, 1500),
                                           gains(Eigen::Vector3d::Constant(200), 0.3), seedAlpha(), options)
                               .toJson();
  for (const char* c : {"a", "b", "c", "d"})
    for (const char* k : {"holds", "lhs", "rhs"}) EXPECT_TRUE(j["conditions"][c].contains(k)) << c << k;
  for (const char* k : {"all_hold", "alpha", "gamma_max", "beta_max", "rho_bound"}) EXPECT_TRUE(j.contains(k)) << k;
}

}  // namespace
}  // namespace ejtune
