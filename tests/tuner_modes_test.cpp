// Strict and relaxed tuning (SPEC §5): strict results satisfy (a)–(d) with the certified upper
// value of α — checked here from the inequalities themselves, not through the conditions code —
// strict and infeasible says why, and relaxed never returns gains that failed verification
// without saying so.
#include <gtest/gtest.h>

#include <cmath>

#include "model/arm_file.hpp"
#include "tuner/tuner.hpp"

namespace ejtune {
namespace {

Arm seedArm(const Eigen::Vector3d& stiffness) {
  return loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml").withStiffness(stiffness);
}

// A small budget: these tests are about what the result promises, not how fast it is.
TuneOptions quickOptions(TuneMode mode) {
  TuneOptions o;
  o.mode = mode;
  o.stage1_starts = 1;
  o.stage1_seconds = 0.5;
  o.stage2_evaluations = 60;
  o.scan_periods = 3;
  o.scan_ramps = 2;
  o.global = false;
  o.threads = 2;
  o.adversarial.rounds = 0;  // the given scenarios alone
  return o;
}

TEST(StrictTuning, SatisfiesTheConditionsWithTheCertifiedAlpha) {
  const Arm arm = seedArm({2100, 4500, 1500});
  const TuneResult r = tune(arm, {seedScenario()}, heldOutScenarios(arm, 2, 1), quickOptions(TuneMode::strict));
  ASSERT_TRUE(r.feasible) << r.reason;
  ASSERT_TRUE(r.alpha_result);
  ASSERT_TRUE(r.alpha_result->certified);
  const double alpha = r.alpha_result->upper;  // the safe side of the bracket
  EXPECT_EQ(r.alpha, alpha);
  EXPECT_GE(alpha, 339.44 * (1 - 1e-4));  // SPEC §1: α = 339.44 for the seed arm
  ASSERT_TRUE(r.gains.gamma);
  const double gamma = *r.gains.gamma, beta = r.gains.gains.beta;
  const Eigen::VectorXd& K = arm.drives.stiffness;
  EXPECT_GT(K.minCoeff(), gamma * alpha) << "(a)";
  EXPECT_GT(r.gains.gains.kp.minCoeff(), alpha) << "(b)";
  EXPECT_GT(gamma, 2.0) << "(c)";
  EXPECT_GT(beta, 0.0) << "(d)";
  EXPECT_LT(beta, (gamma - 2.0) / (2.0 * gamma)) << "(d)";
  // The JSON says the same, as `check` prints it.
  const nlohmann::json j = r.toJson();
  EXPECT_TRUE(j["conditions"]["all_hold"].get<bool>());
  for (const char* c : {"a", "b", "c", "d"}) EXPECT_TRUE(j["conditions"]["conditions"][c]["holds"].get<bool>()) << c;
  // And the tuning scenario converged in the verification.
  EXPECT_TRUE(r.verification->tuning().allConverged());
}

TEST(StrictTuning, InfeasibleStiffnessSaysWhy) {
  const Arm arm = seedArm({1500, 1000, 500});  // λ_min(K) = 500 ≤ 2α ≈ 679
  const TuneResult r = tune(arm, {seedScenario()}, {}, quickOptions(TuneMode::strict));
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("λ_min(K)"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("2α"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.verification);  // nothing was tuned
  EXPECT_FALSE(r.toJson()["feasible"].get<bool>());
}

TEST(StrictTuning, UnreachableTorqueLimitIsNoSolution) {
  TuneOptions o = quickOptions(TuneMode::strict);
  o.alpha = 339.44;
  o.limits.torque = Eigen::Vector3d::Constant(5.0);  // below the gravity torque at q_d
  o.max_horizon = 30.0;
  const TuneResult r = tune(seedArm({2100, 4500, 1500}), {seedScenario()}, {}, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find("torque"), std::string::npos) << r.reason;
}

// Bounds that leave nothing that converges: relaxed mode still returns the best it found, and
// says, in warnings and in the verification, that it failed.
TEST(RelaxedTuning, NeverHidesAFailedVerification) {
  TuneOptions o = quickOptions(TuneMode::relaxed);
  o.alpha = 339.44;
  o.bounds.kp_over_beta = Range{1.0, 2.0};  // far too soft to hold the arm up
  o.bounds.kd = Range{0.1, 0.2};
  o.max_horizon = 30.0;
  const TuneResult r = tune(seedArm({2100, 4500, 1500}), {seedScenario()}, {}, o);
  EXPECT_TRUE(r.feasible);
  ASSERT_TRUE(r.verification);
  EXPECT_FALSE(r.verification->all().allConverged());
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("did not converge") != std::string::npos;
  EXPECT_TRUE(warned);
  const nlohmann::json j = r.toJson();
  EXPECT_FALSE(j["verification"]["all_converged"].get<bool>());
  EXPECT_FALSE(j["warnings"].empty());
  EXPECT_NE(r.briefReport().find("WARNING"), std::string::npos);
}

TEST(RelaxedTuning, ReportsConditionsItDoesNotImpose) {
  TuneOptions o = quickOptions(TuneMode::relaxed);
  o.alpha = 339.44;
  const TuneResult r = tune(seedArm({1500, 1000, 500}), {seedScenario()}, {}, o);
  EXPECT_TRUE(r.feasible);
  ASSERT_TRUE(r.check);
  EXPECT_FALSE(r.check->conditions.all_hold);
  const nlohmann::json j = r.toJson();
  EXPECT_FALSE(j["conditions"]["all_hold"].get<bool>());
  bool warned = false;
  for (const auto& w : r.warnings) warned = warned || w.find("conditions do not hold") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(TuneJson, HasTheSpecKeys) {
  TuneOptions o = quickOptions(TuneMode::relaxed);
  o.alpha = 339.44;
  o.stage2_evaluations = 10;
  const TuneResult r = tune(seedArm({2100, 4500, 1500}), {seedScenario()}, {}, o);
  const nlohmann::json j = r.toJson();
  for (const char* key : {"gains", "mode", "conditions", "predicted", "verification"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"kp", "kd", "beta", "gamma", "trigger", "period", "threshold", "min_dwell", "ramp"})
    EXPECT_TRUE(j["gains"].contains(key)) << key;
  EXPECT_TRUE(j["gains"]["threshold"].is_null());  // timer trigger
  EXPECT_TRUE(j["gains"]["min_dwell"].is_null());
  for (const char* key : {"scenarios", "converged", "worst_time", "mean_time", "per_scenario"})
    EXPECT_TRUE(j["verification"].contains(key)) << key;
  EXPECT_EQ(j["verification"]["per_scenario"].size(), 1u);
  EXPECT_EQ(j["mode"], "relaxed");
  EXPECT_EQ(j["tuning_scenarios"], 1);
  EXPECT_TRUE(j["adversarial"].is_null());  // no rounds asked
  ASSERT_TRUE(j["claim"].is_object());
  EXPECT_FALSE(j["claim"]["conditions_proven"].get<bool>());  // relaxed proves nothing
  EXPECT_NE(j["claim"]["statement"].get<std::string>().find("relaxed: nothing is proven"), std::string::npos);
}

}  // namespace
}  // namespace ejtune
