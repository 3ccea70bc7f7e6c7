// Strict tuning of an uncertain arm (SPEC §5 "Uncertainty", issue 12 item 3): the conditions are
// imposed with the sup of α over the payload range and λ_min of the softest springs (1 − r)K.
// Checked from the inequalities themselves, with α's truth from the closed form of the seed arm
// straight up with the heaviest tip payload (A_j = m_j l_j/2 + l_j (Σ_{i>j} m_i + m_p)).
#include <gtest/gtest.h>

#include <algorithm>

#include "model/arm_file.hpp"
#include "tuner/tuner.hpp"

namespace ejtune {
namespace {

double seedStraightUp(double payload) {
  const double m[3] = {10.0, 7.5, 5.0};
  double A[3];
  for (int j = 0; j < 3; ++j) {
    double distal = payload;
    for (int i = j + 1; i < 3; ++i) distal += m[i];
    A[j] = m[j] / 2 + distal;  // l_j = 1
  }
  Eigen::Matrix3d W;
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c) {
      double sum = 0.0;
      for (int j = std::max(k, c); j < 3; ++j) sum += A[j];
      W(k, c) = 9.81 * sum;
    }
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(W).eigenvalues().maxCoeff();
}

Arm uncertainSeedArm(const Eigen::Vector3d& stiffness) {
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(stiffness);
  arm.uncertainty.payload = PayloadUncertainty{0.0, 3.0, {}};
  arm.uncertainty.stiffness_tolerance = 0.15;
  return arm;
}

TuneOptions quickOptions() {
  TuneOptions o;
  o.mode = TuneMode::strict;
  o.stage1_starts = 1;
  o.stage1_seconds = 0.5;
  o.stage2_evaluations = 60;
  o.scan_periods = 3;
  o.scan_ramps = 2;
  o.global = false;
  o.threads = 2;
  return o;
}

TEST(UncertainStrictTuning, ImposesTheConditionsForTheWorstCase) {
  const Arm arm = uncertainSeedArm({2100, 4500, 1500});
  const TuneResult r = tune(arm, {seedScenario()}, {}, quickOptions());
  ASSERT_TRUE(r.feasible) << r.reason;
  const double worst_alpha = seedStraightUp(3.0);
  EXPECT_GE(r.alpha, worst_alpha * (1 - 1e-12));
  EXPECT_LE(r.alpha, worst_alpha * (1 + 1e-3));
  ASSERT_TRUE(r.gains.gamma);
  const double gamma = *r.gains.gamma, beta = r.gains.gains.beta;
  EXPECT_GT(0.85 * 1500, gamma * r.alpha) << "(a) with the softest springs";
  EXPECT_GT(r.gains.gains.kp.minCoeff(), r.alpha) << "(b)";
  EXPECT_GT(gamma, 2.0) << "(c)";
  EXPECT_GT(beta, 0.0) << "(d)";
  EXPECT_LT(beta, (gamma - 2.0) / (2.0 * gamma)) << "(d)";
  const nlohmann::json j = r.toJson();
  EXPECT_TRUE(j["conditions"]["all_hold"].get<bool>());
  EXPECT_NEAR(j["conditions"]["conditions"]["a"]["lhs"].get<double>(), 0.85 * 1500, 1e-9);
  EXPECT_EQ(j["conditions"]["worst_case"]["alpha_payload"].get<double>(), 3.0);
  EXPECT_NEAR(j["conditions"]["worst_case"]["stiffness_scale"].get<double>(), 0.85, 1e-15);
}

// λ_min(K) = 1100: the nominal plant admits gains (1100 > 2·339.44), the worst case does not
// (0.85·1100 = 935 ≤ 2·479.37): strict tuning must refuse, and say why.
TEST(UncertainStrictTuning, ToleranceThatLeavesNoGainsIsInfeasible) {
  ASSERT_GT(1100.0, 2 * seedStraightUp(0.0));
  ASSERT_LT(0.85 * 1100.0, 2 * seedStraightUp(3.0));
  const TuneResult r = tune(uncertainSeedArm({2100, 4500, 1100}), {seedScenario()}, {}, quickOptions());
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("λ_min(K) = 935"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.verification);
}

}  // namespace
}  // namespace ejtune
