// α on URDF arms (SPEC §3) against independent computations: the seed arm as a URDF has the
// planar arm's α = 339.44; for the iiwa, within its joint limits, a dense multi-start search
// written here (NLopt BOBYQA from the best of many samples) must land inside the certified
// bracket, and the bracket must be at most 1 % wide.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <nlopt.hpp>
#include <random>

#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"

namespace ejtune {
namespace {

const std::string kArms = std::string(EJTUNE_SOURCE_DIR) + "/arms/";

double hessianNorm(const RigidBodyModel& model, const Eigen::VectorXd& q) {
  const int n = model.dof();
  Eigen::MatrixXd G(n, n);
  model.gravityJacobian(q, G);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(G, Eigen::EigenvaluesOnly).eigenvalues().cwiseAbs().maxCoeff();
}

// ‖∂²U/∂q²‖₂ from central differences of the potential alone: no model derivative involved.
double finiteDifferenceHessianNorm(const RigidBodyModel& model, const Eigen::VectorXd& q) {
  const int n = model.dof();
  const double h = 1e-4;
  Eigen::MatrixXd H(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      auto at = [&](double si, double sj) {
        Eigen::VectorXd x = q;
        x[i] += si * h;
        x[j] += sj * h;
        return model.potential(x);
      };
      H(i, j) = (at(1, 1) - at(1, -1) - at(-1, 1) + at(-1, -1)) / (4 * h * h);
    }
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H, Eigen::EigenvaluesOnly).eigenvalues().cwiseAbs().maxCoeff();
}

struct SearchResult {
  double value = 0.0;
  Eigen::VectorXd argmax;
};

// The independent lower side: 20000 uniform samples of the box, BOBYQA from the best 30.
SearchResult multiStartSearch(const RigidBodyModel& model, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const int n = model.dof();
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::pair<double, Eigen::VectorXd>> samples;
  for (int s = 0; s < 20000; ++s) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = lower[i] + u(rng) * (upper[i] - lower[i]);
    samples.emplace_back(hessianNorm(model, q), q);
  }
  std::partial_sort(samples.begin(), samples.begin() + 30, samples.end(),
                    [](const auto& a, const auto& b) { return a.first > b.first; });
  struct Context {
    const RigidBodyModel* model;
  } context{&model};
  SearchResult best;
  for (int s = 0; s < 30; ++s) {
    nlopt::opt opt(nlopt::LN_BOBYQA, n);
    opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + n));
    opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + n));
    opt.set_xtol_rel(1e-10);
    opt.set_maxeval(4000);
    opt.set_max_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) {
          const auto* c = static_cast<Context*>(data);
          return hessianNorm(*c->model, Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()));
        },
        &context);
    std::vector<double> x(samples[s].second.data(), samples[s].second.data() + n);
    double value = 0.0;
    try {
      opt.optimize(x, value);
    } catch (const nlopt::roundoff_limited&) {
    }
    if (value > best.value) best = {value, Eigen::Map<Eigen::VectorXd>(x.data(), n)};
  }
  return best;
}

TEST(UrdfAlpha, SeedArmAsUrdfHasThePlanarAlpha) {
  const Arm urdf = loadArmFile(kArms + "seed-3r-urdf.yaml");
  AlphaOptions options;
  options.method = AlphaOptions::Method::all;
  options.relative_gap = 1e-6;
  const AlphaResult a = computeAlpha(urdf, options);
  ASSERT_TRUE(a.certified) << a.fullReport();
  // SPEC §1: α = 339.44 for the seed arm (straight up or down: ∂g/∂q = −g0 [A_j summed], the
  // planar closed form). Here it must come out of the generic spatial enclosure.
  EXPECT_NEAR(a.lower, 339.44, 0.01);
  EXPECT_LE(a.lower, a.upper);
  EXPECT_LE(a.upper - a.lower, 1e-5 * a.lower);
  const AlphaResult planar = computeAlpha(loadArmFile(kArms + "seed-3r.yaml"), options);
  EXPECT_NEAR(a.lower, planar.lower, 1e-6 * planar.lower);
}

TEST(UrdfAlpha, IiwaBracketIsCertifiedNarrowAndHoldsTheIndependentMaximum) {
  const Arm arm = loadArmFile(kArms + "iiwa7.yaml");
  ASSERT_TRUE(arm.limits.has_value());
  AlphaOptions options;
  options.method = AlphaOptions::Method::all;
  options.relative_gap = 0.01;
  const AlphaResult a = computeAlpha(arm, options);
  ASSERT_TRUE(a.certified) << a.fullReport();
  EXPECT_LE(a.upper - a.lower, 0.01 * a.lower) << a.briefReport();
  // The argmax is a configuration within the limits that attains `lower`.
  ASSERT_EQ(a.argmax.size(), 7);
  EXPECT_TRUE((a.argmax.array() >= arm.limits->lower.array() - 1e-12).all());
  EXPECT_TRUE((a.argmax.array() <= arm.limits->upper.array() + 1e-12).all());
  EXPECT_NEAR(finiteDifferenceHessianNorm(*arm.rigid, a.argmax), a.lower, 1e-5 * a.lower);

  const SearchResult search = multiStartSearch(*arm.rigid, arm.limits->lower, arm.limits->upper);
  EXPECT_LE(search.value, a.upper) << "a configuration beats the certified upper bound";
  EXPECT_GE(search.value, a.lower * (1 - 0.01)) << "the reported lower bound is far above what a search finds?";
  EXPECT_LE(search.value, a.lower * (1 + 0.01));
}

TEST(UrdfAlpha, CommandLineBracketsTheIiwaWithinOnePercent) {
  const std::string command = std::string(EJTUNE_BINARY) + " alpha " + kArms +
                              "iiwa7.yaml --method all --rtol 0.01 --json 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[4096];
  while (size_t got = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, got);
  ASSERT_EQ(pclose(pipe), 0);
  const nlohmann::json alpha = nlohmann::json::parse(out).at("alpha");
  EXPECT_TRUE(alpha.at("certified").get<bool>());
  EXPECT_EQ(alpha.at("domain"), "limits");
  const double lower = alpha.at("lower"), upper = alpha.at("upper");
  EXPECT_LE(lower, upper);
  EXPECT_LE(upper - lower, 0.01 * lower);
  EXPECT_EQ(alpha.at("argmax").size(), 7u);
}

}  // namespace
}  // namespace ejtune
