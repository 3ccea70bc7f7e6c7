// The workspace (SPEC §5, §8): workspace files and their errors, draws from a box, and the
// statistics a sample reports — the Clopper–Pearson bound against its closed form and the
// binomial law it inverts, quantiles against hand-sorted order statistics — and the dwell bound
// against the settle time of a mode computed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "model/arm_file.hpp"
#include "model/input_error.hpp"
#include "tuner/dwell_bound.hpp"
#include "tuner/scenario_set.hpp"
#include "tuner/workspace.hpp"
#include "tuner/workspace_summary.hpp"

namespace ejtune {
namespace {

const Arm& seedArm() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  return arm;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("tuner_workspace_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// P(X ≤ k), X ~ Binomial(n, p), by the textbook sum with exact binomial coefficients.
double binomialCdf(int k, int n, double p) {
  double sum = 0.0, coefficient = 1.0;
  for (int i = 0; i <= k; ++i) {
    if (i > 0) coefficient *= static_cast<double>(n - i + 1) / i;
    sum += coefficient * std::pow(p, i) * std::pow(1.0 - p, n - i);
  }
  return sum;
}

TEST(FailureBound, ZeroFailuresIsTheClosedFormAndAboutThreeOverN) {
  for (int n : {1, 4, 20, 100, 1000}) {
    EXPECT_NEAR(failureUpperBound95(0, n), 1.0 - std::pow(0.05, 1.0 / n), 1e-15);
    EXPECT_NEAR(binomialCdf(0, n, failureUpperBound95(0, n)), 0.05, 1e-12);
  }
  // The rule of three: ≈ 3/N for large N (ln 20 = 2.996).
  EXPECT_NEAR(failureUpperBound95(0, 1000) * 1000, std::log(20.0), 0.01);
}

TEST(FailureBound, InvertsTheBinomialLaw) {
  for (auto [k, n] : {std::pair{1, 10}, std::pair{3, 60}, std::pair{7, 40}, std::pair{13, 60}, std::pair{50, 100}}) {
    const double p = failureUpperBound95(k, n);
    EXPECT_NEAR(binomialCdf(k, n, p), 0.05, 1e-9) << k << "/" << n;
    EXPECT_GT(p, static_cast<double>(k) / n);  // above the observed rate
  }
  EXPECT_EQ(failureUpperBound95(5, 5), 1.0);
  EXPECT_EQ(failureUpperBound95(0, 0), 1.0);
}

TEST(Quantile, InterpolatesBetweenOrderStatistics) {
  // Sorted 1, 2, 3, 4, 10: the median is the third, p90 lies 0.6 of the way from 4 to 10.
  EXPECT_DOUBLE_EQ(*quantile({10, 2, 4, 1, 3}, 0.5), 3.0);
  EXPECT_NEAR(*quantile({10, 2, 4, 1, 3}, 0.9), 4.0 + 0.6 * 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(*quantile({10, 2, 4, 1, 3}, 1.0), 10.0);
  EXPECT_FALSE(quantile({}, 0.5).has_value());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isinf(*quantile({1, 2, inf}, 1.0)));
  EXPECT_DOUBLE_EQ(*quantile({1, 2, inf}, 0.5), 2.0);
}

TEST(WorkspaceSummary, CountsFailuresAsInfiniteTimes) {
  std::vector<ScenarioOutcome> outcomes(4);
  const double times[] = {3.0, 1.0, 2.0};
  for (int k = 0; k < 3; ++k) outcomes[k].converged = true, outcomes[k].convergence_time = times[k];
  const WorkspaceSummary w = summarizeWorkspace(outcomes, 7, "joint domain");
  EXPECT_EQ(w.pairs, 4);
  EXPECT_EQ(w.converged, 3);
  EXPECT_NEAR(*w.median_time, 2.5, 1e-12);  // 1, 2, 3, ∞
  EXPECT_TRUE(std::isinf(*w.worst_time));
  const nlohmann::json j = w.toJson();
  EXPECT_TRUE(j["worst_time"].is_null());
  EXPECT_EQ(j["seed"], 7);
  EXPECT_NEAR(j["failure_bound_95"].get<double>(), failureUpperBound95(1, 4), 0.0);
}

TEST(WorkspaceFile, ReadsRangesAndDrawsWithinThem) {
  const std::string path = writeTemp("box.yaml",
                                     "q0: [[-pi/2, -pi/2], [0, 0.5], [-1, 1]]\n"
                                     "qd: [[0, pi/2], [-0.2, 0.2], [0, 0]]\n");
  const WorkspaceBox box = readWorkspaceFile(path, seedArm());
  const auto pairs = workspaceSample(box, 200, 3);
  for (const Scenario& s : pairs) {
    EXPECT_DOUBLE_EQ(s.q0[0], -M_PI / 2);
    EXPECT_GE(s.q0[1], 0.0);
    EXPECT_LT(s.q0[1], 0.5);
    EXPECT_GE(s.qd[0], 0.0);
    EXPECT_LT(s.qd[0], M_PI / 2);
    EXPECT_DOUBLE_EQ(s.qd[2], 0.0);
  }
  // Over the joint domain a sample is --random's set, pair for pair.
  const auto a = workspaceSample(jointDomainBox(seedArm()), 5, 9), b = randomScenarios(seedArm(), 5, 9);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(a[k].q0, b[k].q0);
    EXPECT_EQ(a[k].qd, b[k].qd);
  }
}

TEST(WorkspaceFile, ErrorsNameTheLineAndField) {
  auto expectError = [](const std::string& text, int line, const std::string& field) {
    const std::string path = writeTemp("bad.yaml", text);
    try {
      readWorkspaceFile(path, seedArm());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  expectError("q0: [[0, 1], [0, 1], [0, 1]]\n", 1, "qd");
  expectError("q0: [[0, 1], [0, 1]]\nqd: [[0, 1], [0, 1], [0, 1]]\n", 1, "q0");
  expectError("q0: [[0, 1], [1, 0], [0, 1]]\nqd: [[0, 1], [0, 1], [0, 1]]\n", 1, "q0[1]");
  expectError("q0: [[0, 1], [0, 1], [0, 9]]\nqd: [[0, 1], [0, 1], [0, 1]]\n", 1, "q0[2]");
  expectError("q0: [[0, 1], [0, 1], [0, 1]]\nqd: [[0, 1], [0, x], [0, 1]]\n", 2, "qd[1][1]");
  expectError("q0: [[0, 1], [0, 1], [0, 1]]\nqd: [[0, 1], [0, 1], [0, 1]]\nq1: 3\n", 3, "q1");
}

TEST(DwellBound, SettleTimeIsTheSlowestModesTwoPercentTime) {
  // At one rest point the bound is ln 50 / σ of the slowest eigenvalue of the closed loop,
  // which an independent eigen-solve of the same matrix gives.
  const ElasticJointPlant plant(seedArm(), DriveModel::reduced);
  const Scenario s{Eigen::Vector3d(0.3, -0.4, 0.5), Eigen::Vector3d(0.3, -0.4, 0.5), "test"};
  WorkspaceBox point = jointDomainBox(seedArm());
  point.q0_lower = point.q0_upper = point.qd_lower = point.qd_upper = s.qd;
  const DwellBound bound(plant, {s}, point, 1);
  const Eigen::Vector3d kp(4000, 8000, 3000), kd(150, 150, 150);
  const Eigen::MatrixXd A = closedLoopMatrix(linearizePlant(plant, s.qd), kp, kd);
  const Eigen::VectorXcd lambda = Eigen::ComplexEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  double sigma = std::numeric_limits<double>::infinity();
  for (int i = 0; i < lambda.size(); ++i) sigma = std::min(sigma, -lambda[i].real());
  ASSERT_GT(sigma, 0.0);
  EXPECT_NEAR(bound.settleTime(kp, kd), std::log(50.0) / sigma, 1e-9 * std::log(50.0) / sigma);
  Candidate c;
  c.kp_over_beta = kp, c.kd = kd, c.ramp = 0.4, c.trigger.period = 0.1;
  EXPECT_NEAR(bound.admit(c).trigger.period, 0.4 + std::log(50.0) / sigma, 1e-9);
  c.trigger.period = 50.0;
  EXPECT_EQ(bound.admit(c).trigger.period, 50.0);  // already long enough
}

}  // namespace
}  // namespace ejtune
