// The theory region against its closed form (the "done when"): seed arm, medium stiffness
// base K_0 = (2100, 4500, 1500), K_P,0 = 200·I, β = 0.3, plane stiffness_scale s ∈ [0.2, 4] ×
// kp_scale k ∈ [0.5, 4], resolution 40.
//
// Derivation. With K = s K_0 and K_P = k K_P,0, conditions (a)–(d) of SPEC §4 hold for some γ iff
//   (b) k λ_min(K_P,0) > α, and some γ has 2 < γ < s λ_min(K_0)/α with β < (γ − 2)/(2γ).
// (γ − 2)/(2γ) = 1/2 − 1/γ grows with γ, so the best γ is the largest, γ → s λ_min(K_0)/α, and
//   β < 1/2 − α/(s λ_min(K_0))   ⇔   s > s* = 2α / ((1 − 2β) λ_min(K_0))   (β < 1/2),
// which also gives γ > 2/(1 − 2β) > 2, i.e. (c). So the region is the rectangle
//   s* < s ≤ 4,   k* = α/λ_min(K_P,0) < k ≤ 4,   of area (4 − s*)(4 − k*).
// With a given γ instead: (a) s > γα/λ_min(K_0), (c) γ > 2, (d) β < (γ − 2)/(2γ), (b) as before.
// α: the seed arm's, from its Hessian of U at the straight-up configuration written out here
// (SPEC §1: α = 339.44 is attained there). U = g0 Σ_j m_j y_j, and with A_j = m_j a_j + l_j Σ_{i>j} m_i
// (a_j = l_j/2), the Hessian at φ_j = π/2 is H_ab = −g0 Σ_{j ≥ max(a,b)} A_j.
#include <gtest/gtest.h>

#include <numbers>

#include "reports/region_report.hpp"
#include "reports/seed_scenarios.hpp"

namespace ejtune {
namespace {

double seedAlpha() {
  const double g0 = 9.81, m[3] = {10.0, 7.5, 5.0};
  const double A[3] = {m[0] * 0.5 + (m[1] + m[2]), m[1] * 0.5 + m[2], m[2] * 0.5};
  Eigen::Matrix3d H;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double sum = 0.0;
      for (int j = std::max(a, b); j < 3; ++j) sum += A[j];
      H(a, b) = -g0 * sum;
    }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues().cwiseAbs().maxCoeff();
}

RegionBase mediumBase() {
  RegionBase base;
  base.arm = seedArm((Eigen::VectorXd(3) << 2100, 4500, 1500).finished());
  base.set.gains = {Eigen::VectorXd::Constant(3, 200), Eigen::VectorXd::Constant(3, 150), 0.3};
  base.q_initial = (Eigen::VectorXd(3) << -std::numbers::pi / 2, 0, 0).finished();
  base.q_desired = (Eigen::VectorXd(3) << std::numbers::pi / 4, 0, std::numbers::pi / 2).finished();
  return base;
}

RegionOptions theoryPlane(double alpha) {
  RegionOptions o;
  o.x = {RegionAxisName::stiffness_scale, 0.2, 4.0};
  o.y = {RegionAxisName::kp_scale, 0.5, 4.0};
  o.resolution = 40;
  o.simulated = false;
  o.theory = [alpha](const RegionSetting& s) { return theoryVerdict(s, alpha); };
  return o;
}

TEST(RegionTheoryArea, SeedAlphaIsTheSpecsValue) { EXPECT_NEAR(seedAlpha(), 339.44, 0.01); }

TEST(RegionTheoryArea, SomeGammaRegionMatchesItsClosedForm) {
  const double alpha = seedAlpha(), beta = 0.3;
  const double s_star = 2 * alpha / ((1 - 2 * beta) * 1500.0), k_star = alpha / 200.0;
  const double exact = (4 - s_star) * (4 - k_star);
  const RegionResult r = runRegion(mediumBase(), theoryPlane(alpha));
  ASSERT_TRUE(r.theory.evaluated);
  EXPECT_NEAR(r.theory.area, exact, 0.03 * exact);   // the bar
  EXPECT_NEAR(r.theory.area, exact, 0.005 * exact);  // what the interpolated boundary gives
  EXPECT_LT(r.cheap_points, r.full_grid);
  // Every sample's verdict is the closed form's (points on the boundary itself excepted).
  for (const auto& s : r.samples) {
    const bool inside = s.x > s_star && s.y > k_star;
    if (std::abs(s.x - s_star) > 1e-9 && std::abs(s.y - k_star) > 1e-9) {
      EXPECT_EQ(s.theory->holds, inside) << s.x << " " << s.y;
    }
  }
}

TEST(RegionTheoryArea, GivenGammaRegionMatchesItsClosedForm) {
  const double alpha = seedAlpha(), gamma = 6.0;  // (d): 0.3 < 4/12 holds; (c) holds
  RegionBase base = mediumBase();
  base.set.gamma = gamma;
  const double s_star = gamma * alpha / 1500.0, k_star = alpha / 200.0;
  const double exact = (4 - s_star) * (4 - k_star);
  const RegionResult r = runRegion(base, theoryPlane(alpha));
  EXPECT_NEAR(r.theory.area, exact, 0.005 * exact);
  // γ = 5 makes (d) fail for β = 0.3 (0.3 < 3/10 is false): nowhere.
  base.set.gamma = 5.0;
  EXPECT_NEAR(runRegion(base, theoryPlane(alpha)).theory.area, 0.0, 1e-12);
}

TEST(RegionTheoryArea, TheConditionsImplyTheStaticMapContracts) {
  // (a)–(d) make the infinite-dwell map a global contraction, so ρ_local < 1 wherever they hold:
  // the theory region lies inside the static one.
  const double alpha = seedAlpha();
  RegionOptions o = theoryPlane(alpha);
  const RegionBase base = mediumBase();
  o.static_map = [&base](const RegionSetting& s) { return staticVerdict(base, s); };
  const RegionResult r = runRegion(base, o);
  ASSERT_TRUE(r.static_map.evaluated);
  EXPECT_NEAR(r.theory_static, r.theory.area, 1e-3 * r.theory.area);
  for (const auto& s : r.samples) {
    if (s.theory->holds) {
      EXPECT_TRUE(s.static_map->contracts) << s.x << " " << s.y;
    }
  }
}

}  // namespace
}  // namespace ejtune
