// identify (issue 24) against closed forms: the least-squares line and Student's t from the
// textbook formulas and tables, the payload regressor and a rest-pose log of a 2R arm from its
// gravity written out by hand, and the plan's D-criterion against random poses.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "analysis/identification.hpp"
#include "analysis/linear_fit.hpp"
#include "analysis/payload_regressor.hpp"
#include "analysis/pose_plan.hpp"
#include "model/arm_file.hpp"
#include "model/input_error.hpp"
#include "model/rest_log.hpp"

namespace ejtune {
namespace {

// arms/planar-2r.yaml: links 0.6 m / 5 kg and 0.5 m / 3 kg, centres of mass at mid-length.
Arm twoLink() { return loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-2r.yaml"); }

// Its gravity torque with a point payload m at [a, c] on link 2, by hand from
// U = g0 [m1 0.3 sin q1 + m2 (0.6 sin q1 + 0.25 sin φ) + m (0.6 sin q1 + a sin φ + c cos φ)], φ = q1 + q2.
Eigen::Vector2d handGravity(const Eigen::Vector2d& q, double m, double a, double c) {
  const double g0 = 9.81, phi = q[0] + q[1];
  const double distal = 3.0 * 0.25 * std::cos(phi) + m * (a * std::cos(phi) - c * std::sin(phi));
  return g0 * Eigen::Vector2d(5.0 * 0.3 * std::cos(q[0]) + (3.0 + m) * 0.6 * std::cos(q[0]) + distal, distal);
}

TEST(LinearFit, MatchesTheTextbookLine) {
  // y = b0 + b1 x: b1 = Sxy/Sxx, b0 = ȳ − b1 x̄, se(b1)² = σ̂²/Sxx, se(b0)² = σ̂²(1/n + x̄²/Sxx).
  const Eigen::VectorXd x = (Eigen::VectorXd(6) << 0.0, 1.0, 2.0, 3.0, 4.0, 5.0).finished();
  const Eigen::VectorXd y = (Eigen::VectorXd(6) << 1.1, 2.9, 5.2, 7.1, 8.8, 11.2).finished();
  Eigen::MatrixXd X(6, 2);
  X.col(0).setOnes();
  X.col(1) = x;
  const LinearFit fit = fitLinear(X, y);
  const double xm = x.mean(), ym = y.mean();
  const double sxx = (x.array() - xm).square().sum(), sxy = ((x.array() - xm) * (y.array() - ym)).sum();
  const double b1 = sxy / sxx, b0 = ym - b1 * xm;
  const double s2 = ((y.array() - b0 - b1 * x.array()).square().sum()) / 4.0;
  EXPECT_NEAR(fit.estimate[1], b1, 1e-12);
  EXPECT_NEAR(fit.estimate[0], b0, 1e-12);
  EXPECT_NEAR(fit.standardError(1), std::sqrt(s2 / sxx), 1e-12);
  EXPECT_NEAR(fit.standardError(0), std::sqrt(s2 * (1.0 / 6 + xm * xm / sxx)), 1e-12);
  EXPECT_EQ(fit.dof, 4);
  EXPECT_TRUE(fit.identifiable[0] && fit.identifiable[1]);
}

TEST(LinearFit, NamesWhatTheNullSpaceHides) {
  // Columns 2 and 3 equal: only their sum is seen; column 1 stays identifiable.
  Eigen::MatrixXd X(4, 3);
  X << 1, 2, 2, 1, -1, -1, 1, 0.5, 0.5, 1, 3, 3;
  const LinearFit fit = fitLinear(X, Eigen::Vector4d(1, 2, 3, 4));
  EXPECT_EQ(fit.rank, 2);
  EXPECT_TRUE(fit.identifiable[0]);
  EXPECT_FALSE(fit.identifiable[1]);
  EXPECT_FALSE(fit.identifiable[2]);
  EXPECT_TRUE(std::isinf(fit.conditionNumber()));
}

// At full rank there is no null space (an empty basis, never indexed: rest_log_fuzzer's UBSan
// found null.row(i) offsetting its null data pointer); at rank 0 everything is in it.
TEST(LinearFit, FullRankHasNoNullSpaceAndRankZeroIdentifiesNothing) {
  Eigen::MatrixXd X(3, 3);
  X << 1, 0, 0, 1, 2, 0, 1, 0, 3;
  const LinearFit full = fitLinear(X, Eigen::Vector3d(1, 3, 7));
  EXPECT_EQ(full.rank, 3);
  EXPECT_EQ(full.identifiable, std::vector<bool>({true, true, true}));
  EXPECT_NEAR(full.estimate[0], 1.0, 1e-12);
  EXPECT_NEAR(full.estimate[1], 1.0, 1e-12);
  EXPECT_NEAR(full.estimate[2], 2.0, 1e-12);
  const LinearFit none = fitLinear(Eigen::MatrixXd::Zero(3, 2), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(none.rank, 0);
  EXPECT_EQ(none.identifiable, std::vector<bool>({false, false}));
  EXPECT_EQ(none.estimate, Eigen::Vector2d::Zero());
}

TEST(LinearFit, StudentQuantilesFromTheTables) {
  EXPECT_NEAR(studentT975(1), 12.7062, 1e-4);
  EXPECT_NEAR(studentT975(10), 2.2281, 1e-4);
  EXPECT_NEAR(studentT975(30), 2.0423, 1e-4);
  EXPECT_NEAR(studentT975(100000), 1.95997, 1e-4);
}

TEST(PayloadRegressor, IsTheHandWrittenGravityOfAPointMass) {
  const Arm arm = twoLink();
  const PayloadRegressor regressor(arm);
  ASSERT_EQ(regressor.parameters(), 3);
  for (const Eigen::Vector2d q : {Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(-1.2, 2.0), Eigen::Vector2d(2.5, 0.4)}) {
    const double m = 1.7, a = 0.42, c = -0.08;
    const Eigen::Vector2d expected = handGravity(q, m, a, c);
    const Eigen::VectorXd got = regressor.nominal(q) + regressor.columns(q) * Eigen::Vector3d(m, m * a, m * c);
    EXPECT_LT((got - expected).norm(), 1e-10 * expected.norm());
  }
}

// A rest-pose log of the 2R arm with stiffness K, offsets o and payload (m, a, c), exact or noisy.
RestLog handLog(const std::vector<Eigen::Vector2d>& poses, const Eigen::Vector2d& K, const Eigen::Vector2d& o, double m,
                double a, double c, double noise = 0.0, int samples = 1) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const int rows = static_cast<int>(poses.size()) * samples;
  Eigen::MatrixXd q(rows, 2), theta(rows, 2), u(rows, 2);
  std::vector<std::string> labels;
  for (int r = 0; r < rows; ++r) {
    const Eigen::Vector2d& pose = poses[r / samples];
    const Eigen::Vector2d torque = handGravity(pose, m, a, c);
    for (int j = 0; j < 2; ++j) {
      q(r, j) = pose[j] + noise * 1e-3 * gauss(rng);
      theta(r, j) = pose[j] + o[j] + torque[j] / K[j] + noise * 1e-3 * gauss(rng);
      u(r, j) = torque[j] + noise * gauss(rng);
    }
    labels.push_back("P" + std::to_string(r / samples));
  }
  return restLogFromSamples(q, theta, u, labels, "hand log");
}

std::vector<Eigen::Vector2d> spreadPoses() {
  return {{0.1, 0.3}, {1.2, -0.8}, {-0.6, 1.9}, {2.4, 0.5}, {-2.0, -1.2}, {0.8, 2.6}, {-1.1, 0.2}, {1.7, -2.2}};
}

TEST(Identify, RecoversExactDataExactly) {
  const Eigen::Vector2d K(8400, 4700), o(0.003, -0.0015);
  const RestLog log = handLog(spreadPoses(), K, o, 1.3, 0.45, 0.05);
  const IdentificationResult r = identify(twoLink(), log);
  ASSERT_TRUE(r.undetermined().empty());
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(*r.stiffness[j].value, K[j], 1e-6 * K[j]);
    EXPECT_NEAR(*r.offset[j].value, o[j], 1e-10);
  }
  EXPECT_NEAR(*r.payload_mass.value, 1.3, 1e-9);
  EXPECT_NEAR(*r.payload_at[0].value, 0.45, 1e-9);
  EXPECT_NEAR(*r.payload_at[1].value, 0.05, 1e-9);
  EXPECT_LT(r.residual_rms.maxCoeff(), 1e-9);
}

TEST(Identify, NoisyIntervalsHoldTheTruth) {
  // Torque noise 0.05 Nm and encoder noise 5e-5 rad, 40 samples per pose.
  const Eigen::Vector2d K(8400, 4700), o(0.003, -0.0015);
  const RestLog log = handLog(spreadPoses(), K, o, 1.3, 0.45, 0.05, 0.05, 40);
  const IdentificationResult r = identify(twoLink(), log);
  ASSERT_TRUE(r.undetermined().empty());
  for (int j = 0; j < 2; ++j) {
    EXPECT_LE(r.stiffness[j].lower, K[j]);
    EXPECT_GE(r.stiffness[j].upper, K[j]);
  }
  EXPECT_LE(r.payload_mass.lower, 1.3);
  EXPECT_GE(r.payload_mass.upper, 1.3);
}

TEST(Identify, OnePoseRepeatedDeterminesNoStiffness) {
  // Every pose the same: the torque never changes, so no K; the payload's three moments from two
  // equations cannot all be had either.
  std::vector<Eigen::Vector2d> same(6, Eigen::Vector2d(0.4, 0.9));
  const RestLog log = handLog(same, Eigen::Vector2d(8400, 4700), Eigen::Vector2d(0, 0), 1.3, 0.45, 0.05, 0.05, 1);
  const IdentificationResult r = identify(twoLink(), log);
  EXPECT_FALSE(r.stiffness[0].value);
  EXPECT_FALSE(r.stiffness[1].value);
  const auto names = r.undetermined();
  EXPECT_NE(std::find(names.begin(), names.end(), "K1"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "K2"), names.end());
  EXPECT_TRUE(!r.payload_mass.value || !r.payload_at[0].value || !r.payload_at[1].value);
  EXPECT_TRUE(r.toJson()["stiffness"]["value"][0].is_null());
}

TEST(RestLog, AveragesEachPoseAndRefusesOneThatMoves) {
  const std::string header = "pose,q1,q2,theta1,theta2,u1,u2\n";
  const RestLog log = parseRestLog(header + "A,0,0,0.001,0,1,2\nB,1,1,1,1,0,0\nA,0.0002,0,0.0012,0,3,4\nC,2,2,2,2,0,0\n",
                                   "log.csv", 2);
  ASSERT_EQ(log.poses.size(), 3u);
  EXPECT_EQ(log.poses[0].samples, 2);
  EXPECT_NEAR(log.poses[0].u[0], 2.0, 1e-15);
  EXPECT_NEAR(log.poses[0].q[0], 0.0001, 1e-15);
  try {
    parseRestLog(header + "A,0,0,0,0,1,2\nB,1,1,1,1,0,0\nA,0.01,0,0,0,1,2\nC,2,2,2,2,0,0\n", "log.csv", 2);
    FAIL() << "a pose spanning 10 mrad was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.field(), "q1");
  }
}

TEST(PosePlan, BeatsRandomPosesOnItsCriterionAndIsReproducible) {
  // D-optimality: the plan's log det is at least that of any random set of the same size drawn
  // from the same box, here 30 of them; the same seed gives the same poses.
  const Arm arm = twoLink();
  PosePlanOptions options;
  options.poses = 6;
  options.candidates = 500;
  const PosePlan plan = planRestPoses(arm, options);
  ASSERT_EQ(plan.poses.size(), 6u);
  EXPECT_FALSE(plan.budget_hit);
  const PosePlan again = planRestPoses(arm, options);
  for (size_t p = 0; p < plan.poses.size(); ++p) EXPECT_EQ(plan.poses[p], again.poses[p]);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int better = 0;
  for (int k = 0; k < 30; ++k) {
    std::vector<Eigen::VectorXd> random;
    for (int p = 0; p < 6; ++p) random.push_back(Eigen::Vector2d(angle(rng), angle(rng)));
    const ExpectedErrors e = expectedErrors(arm, random, options.noise);
    if (e.stiffness[0] < plan.expected.stiffness[0] && e.stiffness[1] < plan.expected.stiffness[1]) ++better;
  }
  EXPECT_EQ(better, 0) << "random poses beat the plan on both stiffness errors";
}

}  // namespace
}  // namespace ejtune
