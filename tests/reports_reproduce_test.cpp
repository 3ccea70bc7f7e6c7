// `reproduce`: the seed scenarios re-run, measured the way the report looks at them, against
// independent derivations (the PD baseline's rest point from a Newton solve written here, the
// learned values' limits g(q_d) and q_d + K⁻¹g(q_d), a synthetic run with known oscillation).
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "reports/reproduce.hpp"

namespace ejtune {
namespace {

const SeedRunOutcome& find(const ReproduceResult& r, const std::string& name) {
  for (const auto& o : r.scenarios)
    if (o.scenario.name == name) return o;
  throw std::runtime_error("no scenario " + name);
}

const ReproduceResult& seedRuns() {
  static const ReproduceResult r = reproduceSeedScenarios({});
  return r;
}

// PD at rest (SPEC §2 baseline): K(θ − q) = K_P'(q_d − θ) and g(q) = K(θ − q), so
// F(q) = g(q) − K_P'(q_d − q − K⁻¹g(q)) = 0. Newton with a central-difference Jacobian of g.
Eigen::VectorXd pdRestPoint(const Arm& arm, const SeedScenario& s) {
  const int n = arm.dof();
  const Eigen::VectorXd kp = s.kp / s.beta, K = s.stiffness;
  auto g = [&](const Eigen::VectorXd& q) {
    Eigen::VectorXd out(n);
    arm.rigid->gravity(q, out);
    return out;
  };
  auto F = [&](const Eigen::VectorXd& q) {
    return Eigen::VectorXd(g(q) - kp.cwiseProduct(s.q_desired - q - g(q).cwiseQuotient(K)));
  };
  Eigen::VectorXd q = s.q_desired;
  for (int it = 0; it < 50; ++it) {
    Eigen::MatrixXd J(n, n);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
      h[j] = 1e-6;
      J.col(j) = (F(q + h) - F(q - h)) / 2e-6;
    }
    const Eigen::VectorXd step = J.lu().solve(-F(q));
    q += step;
    if (step.cwiseAbs().maxCoeff() < 1e-13) break;
  }
  return q;
}

TEST(ReportsReproduce, FiveScenariosAsInSpecSeven) {
  const auto s = seedScenarios();
  ASSERT_EQ(s.size(), 5u);
  EXPECT_EQ(s[0].name, "high");
  EXPECT_EQ(s[4].name, "low-kd200");
  for (const auto& x : s) EXPECT_NEAR(x.q_initial[0], -std::numbers::pi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(s[3].beta, 1.0 / 400);
  EXPECT_DOUBLE_EQ(s[0].horizon, 12.0);
  EXPECT_DOUBLE_EQ(s[2].q_desired.norm(), 0.0);
}

TEST(ReportsReproduce, MeasuresASyntheticRunWithKnownOscillation) {
  // q_1 = q_d + 0.03 sin(2π t) over 30 s, sampled finely; updates every 3 s with errors halving.
  SimulationResult run;
  const Eigen::VectorXd qd = Eigen::VectorXd::Zero(2);
  run.series.dof = 2;
  for (int k = 0; k <= 30000; ++k) {
    const double t = k * 1e-3;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(8);
    x[0] = 0.03 * std::sin(2 * std::numbers::pi * t);
    x[2] = 0.5 * x[0];  // θ_1 swings half as far
    run.series.time.push_back(t);
    run.series.state.push_back(x);
    run.series.torque.push_back(Eigen::VectorXd::Zero(2));
  }
  run.final_time = 30.0;
  for (int i = 1; i <= 9; ++i) {
    UpdateRecord u;
    u.time = 3.0 * i;
    u.error = std::pow(0.5, i);
    run.updates.push_back(u);
  }
  const ScenarioMeasures m = measureRun(run, run, 3.0, qd);
  EXPECT_NEAR(m.residual_error, 0.03, 1e-6);
  EXPECT_NEAR(m.link_amplitude, 0.03, 1e-6);
  EXPECT_NEAR(m.theta_amplitude, 0.015, 1e-6);
  EXPECT_NEAR(m.observed_ratio, 0.5, 1e-12);
  EXPECT_EQ(m.updates, 9);
  EXPECT_FALSE(m.converged);
}

TEST(ReportsReproduce, SeedRunsBehaveAsThePhysicsSays) {
  const ReproduceResult& r = seedRuns();
  ASSERT_EQ(r.scenarios.size(), 5u);
  // medium-zero: the report saw convergence in ~5 updates; so does the simulator (SPEC §2's
  // criterion), and the learned values reach their limits u → g(q_d), θ_d → q_d + K⁻¹g(q_d).
  const SeedRunOutcome& mz = find(r, "medium-zero");
  EXPECT_TRUE(mz.measured.converged);
  EXPECT_LE(mz.measured.iterations, 7);
  const UpdateRecord& last = mz.iterative.updates.back();
  EXPECT_LT((last.u - mz.gravity_at_target).cwiseAbs().maxCoeff(), 0.05);
  const Eigen::VectorXd limit = mz.scenario.q_desired + mz.gravity_at_target.cwiseQuotient(mz.scenario.stiffness);
  EXPECT_LT((last.theta_d - limit).cwiseAbs().maxCoeff(), 1e-4);
  // low-kd200: no convergence and θ oscillates more than with the report's high K_D.
  const SeedRunOutcome& kd200 = find(r, "low-kd200");
  EXPECT_FALSE(kd200.measured.converged);
  EXPECT_GT(kd200.measured.theta_amplitude, 5 * find(r, "low").measured.theta_amplitude);
  // The theory column: the report chose γ = 35 for "high" inside the bounds and said "medium"
  // violates (a) (λ_min(K) = 1500 < γα = 5·339.44) and (b) (200 < α); SPEC §4 gives ρ_local ≈ 0.27
  // for "high". q_d = 0 puts every link horizontal, where ∂g/∂q = 0, so ρ_local = 0 there.
  EXPECT_EQ(find(r, "high").conditions_summary, "all hold");
  EXPECT_NE(find(r, "medium").conditions_summary.find("(a), (b)"), std::string::npos);
  EXPECT_NEAR(find(r, "high").rho_local, 0.27, 0.005);
  EXPECT_NEAR(mz.rho_local, 0.0, 1e-12);
  EXPECT_NEAR(r.alpha, 339.44, 0.01);
  // Every iterative run ends closer to q_d than its PD baseline (which has no gravity learning).
  for (const auto& o : r.scenarios) EXPECT_LT(o.measured.final_error, o.measured.pd_final_error) << o.scenario.name;
}

TEST(ReportsReproduce, PdBaselineSettlesAtItsStaticRestPoint) {
  const ReproduceResult& r = seedRuns();
  for (const char* name : {"high", "medium"}) {
    const SeedRunOutcome& o = find(r, name);
    const Eigen::VectorXd q = pdRestPoint(seedArm(o.scenario.stiffness), o.scenario);
    EXPECT_LT((o.pd.final_q - q).cwiseAbs().maxCoeff(), 2e-3) << name;
    EXPECT_NEAR(o.pd.final_error, (o.scenario.q_desired - q).norm(), 2e-3) << name;
  }
}

TEST(ReportsReproduce, WritesEveryFigureKindAndAJsonPerScenario) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ejtune-reproduce-test-" + std::to_string(getpid()))).string();
  std::filesystem::remove_all(dir);
  const auto figures = writeReproduceReport(seedRuns(), dir);
  EXPECT_EQ(figures.size(), 30u);  // 6 kinds × 5 scenarios
  for (const auto& f : figures) {
    EXPECT_TRUE(f.rendered) << f.name << ": " << f.error;
    for (const auto& file : {f.script, f.svg, f.png}) EXPECT_TRUE(std::filesystem::exists(f.directory + "/" + file)) << file;
  }
  for (const char* kind : {"errors", "theta-delta", "torques", "learned-u", "theta-d", "pd-vs-iterative"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/medium/medium-" + std::string(kind) + ".png")) << kind;
  for (const auto& s : seedScenarios()) {
    std::ifstream in(dir + "/" + s.name + ".json");
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const char* key : {"updates", "final", "converged", "convergence_time", "diverged", "peak_torque"})
      EXPECT_TRUE(j["iterative"].contains(key)) << s.name << " " << key;
    EXPECT_EQ(j["scenario"]["report_saw"], s.report_saw);
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/index.html"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/report.md"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ejtune
