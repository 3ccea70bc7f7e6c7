// α (SPEC §3) as a specification: the bracket [lower, upper] contains the true α, which here
// comes from closed forms, dense grids and a test-side brute force (tests/alpha_reference.hpp),
// never from computeAlpha itself.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"
#include "tests/alpha_reference.hpp"

namespace ejtune {
namespace {

Arm loadData(const std::string& name) { return loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/" + name); }

AlphaOptions certifiedOnly(double relative_gap = 1e-9) {
  AlphaOptions o;
  o.method = AlphaOptions::Method::certified;
  o.relative_gap = relative_gap;
  return o;
}

Eigen::VectorXd domainLower(const Arm& arm) {
  return arm.limits ? arm.limits->lower : Eigen::VectorXd::Constant(arm.dof(), -M_PI);
}
Eigen::VectorXd domainUpper(const Arm& arm) {
  return arm.limits ? arm.limits->upper : Eigen::VectorXd::Constant(arm.dof(), M_PI);
}

void expectInside(const AlphaResult& r, const Arm& arm) {
  ASSERT_EQ(r.argmax.size(), arm.dof());
  if (!arm.limits) return;
  for (int i = 0; i < arm.dof(); ++i) {
    EXPECT_GE(r.argmax[i], arm.limits->lower[i]);
    EXPECT_LE(r.argmax[i], arm.limits->upper[i]);
  }
}

// --- Closed form: centres of mass on the link axes, α with the arm straight up ---------------

TEST(AlphaClosedForm, SeedArmIs339_4365StraightUp) {
  const Arm arm = loadData("arms/seed-3r.yaml");
  const double alpha = test::straightUpAlpha(arm);
  EXPECT_NEAR(alpha, 339.4365, 5e-5);  // SPEC §1 and the issue: 339.4365…
  // Straight up (and straight down) attain it.
  EXPECT_NEAR(test::handNorm(arm, Eigen::Vector3d(M_PI / 2, 0, 0)), alpha, 1e-12 * alpha);
  EXPECT_NEAR(test::handNorm(arm, Eigen::Vector3d(-M_PI / 2, 0, 0)), alpha, 1e-12 * alpha);

  const AlphaResult r = computeAlpha(arm, certifiedOnly());
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(r.stop_reason, "gap reached");
  EXPECT_LE(r.lower, alpha * (1 + 1e-13));
  EXPECT_GE(r.upper, alpha);
  EXPECT_LE(r.upper - r.lower, 1e-9 * r.lower);
  // The argmax is the arm pointing straight up or down: φ_j = ±π/2 for every link.
  EXPECT_NEAR(std::abs(r.argmax[0]), M_PI / 2, 1e-6);
  EXPECT_NEAR(r.argmax[1], 0.0, 1e-6);
  EXPECT_NEAR(r.argmax[2], 0.0, 1e-6);
}

TEST(AlphaClosedForm, RandomOnAxisArmsOneToSixLinks) {
  std::mt19937 rng(7);
  for (int n = 1; n <= 6; ++n) {
    Arm arm = test::randomArm(n, rng, false);
    for (auto& L : arm.links) L.com_across = 0.0;
    rebuildPlanarModel(arm);
    const double alpha = test::straightUpAlpha(arm);
    EXPECT_NEAR(test::handNorm(arm, Eigen::VectorXd::Unit(n, 0) * (M_PI / 2)), alpha, 1e-12 * alpha);
    for (auto method : {AlphaOptions::Method::certified, AlphaOptions::Method::all}) {
      AlphaOptions o = certifiedOnly();
      o.method = method;
      o.samples = 2000;
      const AlphaResult r = computeAlpha(arm, o);
      SCOPED_TRACE("n = " + std::to_string(n) + ", method " + r.method);
      EXPECT_LE(r.lower, alpha * (1 + 1e-13));
      EXPECT_GE(r.upper, alpha);
      EXPECT_LE(r.upper - r.lower, 1e-9 * alpha);
      EXPECT_NEAR(test::handNorm(arm, r.argmax), r.lower, 1e-11 * alpha);
    }
  }
}

// --- 2R arms with off-axis centres of mass: a dense grid --------------------------------------

// Grid over the domain including its edges; its maximum is a lower bound of α and, for a fine
// grid, within O(h²) of it.
double gridMaximum(const Arm& arm, int points) {
  const Eigen::VectorXd lo = domainLower(arm), hi = domainUpper(arm);
  double best = 0.0;
  for (int a = 0; a < points; ++a)
    for (int b = 0; b < points; ++b) {
      const Eigen::Vector2d q(lo[0] + (hi[0] - lo[0]) * a / (points - 1), lo[1] + (hi[1] - lo[1]) * b / (points - 1));
      best = std::max(best, test::handNorm(arm, q));
    }
  return best;
}

TEST(AlphaGrid, TwoLinkOffAxisBracketContainsGridMaximum) {
  for (const char* file : {"tests/data/2r-offaxis.yaml", "tests/data/2r-offaxis-limits.yaml"}) {
    SCOPED_TRACE(file);
    const Arm arm = loadData(file);
    const double grid = gridMaximum(arm, 1201);
    const AlphaResult r = computeAlpha(arm, AlphaOptions{});
    EXPECT_TRUE(r.certified);
    EXPECT_GE(r.upper, grid);
    // The grid misses the maximum by at most ~(h/2)²·|f''| (h ≈ 5e-3 rad on the torus).
    EXPECT_GE(r.lower, grid * (1 - 1e-4));
    EXPECT_LE(r.upper - r.lower, 1e-9 * r.lower);
    expectInside(r, arm);
    EXPECT_NEAR(test::handNorm(arm, r.argmax), r.lower, 1e-11 * r.lower);
  }
}

// --- Up to five links, off-axis, joint limits: the test's own brute force -----------------------

TEST(AlphaBruteForce, PlanarArmsUpToFiveLinksWithLimits) {
  std::mt19937 rng(2024);
  for (int n = 2; n <= 5; ++n)
    for (int trial = 0; trial < 3; ++trial) {
      const Arm arm = test::randomArm(n, rng, trial != 0);
      SCOPED_TRACE("n = " + std::to_string(n) + ", trial " + std::to_string(trial));
      const test::Reference brute = test::bruteForceAlpha(arm, domainLower(arm), domainUpper(arm), 20000, 6, 11 * n + trial);
      AlphaOptions o = certifiedOnly(1e-6);
      o.max_seconds = 30;
      const AlphaResult r = computeAlpha(arm, o);
      EXPECT_EQ(r.stop_reason, "gap reached");
      EXPECT_GE(r.upper, brute.value);           // contains the true α (≥ the brute force)
      EXPECT_GE(r.lower, brute.value * (1 - 1e-9));  // and finds it at least as well
      EXPECT_LE(r.upper - r.lower, 1e-6 * r.lower);
      expectInside(r, arm);
    }
}

TEST(AlphaBruteForce, ArmFilesWithLimits) {
  for (const char* file : {"tests/data/seed-3r-limits.yaml", "tests/data/4r-offaxis-limits.yaml",
                           "tests/data/5r-offaxis-limits.yaml"}) {
    SCOPED_TRACE(file);
    const Arm arm = loadData(file);
    const test::Reference brute = test::bruteForceAlpha(arm, domainLower(arm), domainUpper(arm), 20000, 6, 5);
    const AlphaResult r = computeAlpha(arm, AlphaOptions{});
    EXPECT_EQ(r.stop_reason, "gap reached");
    EXPECT_GE(r.upper, brute.value);
    EXPECT_GE(r.lower, brute.value * (1 - 1e-9));
    EXPECT_LE(r.upper - r.lower, 1e-9 * r.lower);
    expectInside(r, arm);
  }
}

// --- The certified bound against samples, limits, seeds ------------------------------------------

TEST(AlphaCertified, UpperBoundsEverySample) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const char* file : {"arms/seed-3r.yaml", "tests/data/4r-offaxis.yaml", "tests/data/4r-offaxis-limits.yaml",
                           "tests/data/6r-limits.yaml"}) {
    SCOPED_TRACE(file);
    const Arm arm = loadData(file);
    const AlphaResult r = computeAlpha(arm, certifiedOnly(1e-4));
    const Eigen::VectorXd lo = domainLower(arm), hi = domainUpper(arm);
    double sampled = 0.0;
    for (int k = 0; k < 20000; ++k) {
      Eigen::VectorXd q(arm.dof());
      for (int i = 0; i < q.size(); ++i) q[i] = lo[i] + unit(rng) * (hi[i] - lo[i]);
      sampled = std::max(sampled, test::handNorm(arm, q));
    }
    EXPECT_GE(r.upper, sampled);
    AlphaOptions s;
    s.method = AlphaOptions::Method::sampling;
    s.sampler = AlphaOptions::Sampler::uniform;
    EXPECT_GE(r.upper, computeAlpha(arm, s).lower);
    s.sampler = AlphaOptions::Sampler::sobol;
    EXPECT_GE(r.upper, computeAlpha(arm, s).lower);
  }
}

TEST(AlphaCertified, JointLimitsNeverIncreaseAlpha) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    const Arm limited = test::randomArm(2 + trial % 4, rng, true);
    Arm torus = limited;
    torus.limits.reset();
    const AlphaResult on_torus = computeAlpha(torus, certifiedOnly(1e-6));
    const AlphaResult on_limits = computeAlpha(limited, certifiedOnly(1e-6));
    EXPECT_LE(on_limits.lower, on_torus.upper);
    expectInside(on_limits, limited);
  }
}

TEST(AlphaCertified, BudgetStopSaysSoAndStillHolds) {
  const Arm arm = loadData("tests/data/5r-offaxis-limits.yaml");
  AlphaOptions o = certifiedOnly(0.0);
  o.max_boxes = 200;
  const AlphaResult r = computeAlpha(arm, o);
  EXPECT_EQ(r.stop_reason, "budget (boxes)");
  EXPECT_TRUE(r.certified);
  const test::Reference brute = test::bruteForceAlpha(arm, domainLower(arm), domainUpper(arm), 5000, 4, 3);
  EXPECT_GE(r.upper, brute.value);
  EXPECT_GT(r.upper, r.lower);
}

TEST(AlphaCertified, GenericEnclosurePathAgreesWithPlanarPath) {
  for (const char* file : {"arms/seed-3r.yaml", "tests/data/2r-offaxis-limits.yaml", "tests/data/seed-3r-limits.yaml",
                           "tests/data/4r-offaxis.yaml"}) {
    SCOPED_TRACE(file);
    const Arm arm = loadData(file);
    AlphaOptions o = certifiedOnly(1e-4);
    const AlphaResult planar = computeAlpha(arm, o);
    o.box_bound = AlphaOptions::BoxBound::enclosure;
    const AlphaResult generic = computeAlpha(arm, o);
    EXPECT_EQ(generic.details["certified"]["bound"], "enclosure");
    EXPECT_EQ(planar.details["certified"]["bound"], "planar structure");
    EXPECT_EQ(generic.stop_reason, "gap reached");
    // Both brackets hold, so they overlap; both contain the brute force.
    EXPECT_LE(generic.lower, planar.upper);
    EXPECT_LE(planar.lower, generic.upper);
    const test::Reference brute = test::bruteForceAlpha(arm, domainLower(arm), domainUpper(arm), 5000, 4, 1);
    EXPECT_GE(generic.upper, brute.value);
    EXPECT_LE(generic.upper - generic.lower, 1e-4 * generic.lower);
  }
}

TEST(AlphaSampling, SameSeedSameAnswerOtherSeedOtherSamples) {
  const Arm arm = loadData("tests/data/4r-offaxis-limits.yaml");
  for (auto sampler : {AlphaOptions::Sampler::sobol, AlphaOptions::Sampler::uniform}) {
    AlphaOptions o;
    o.method = AlphaOptions::Method::sampling;
    o.sampler = sampler;
    o.samples = 3000;
    o.seed = 42;
    const AlphaResult a = computeAlpha(arm, o), b = computeAlpha(arm, o);
    EXPECT_EQ(a.lower, b.lower);
    EXPECT_EQ(a.argmax, b.argmax);
    EXPECT_FALSE(a.certified);
    EXPECT_EQ(a.upper, std::numeric_limits<double>::infinity());
    EXPECT_TRUE(a.toJson()["upper"].is_null());
    o.seed = 43;
    EXPECT_NE(computeAlpha(arm, o).argmax, a.argmax);
    // Every sample is a configuration: the lower bound is attained at the argmax.
    EXPECT_NEAR(test::handNorm(arm, a.argmax), a.lower, 1e-11 * a.lower);
    expectInside(a, arm);
  }
  AlphaOptions all;
  all.samples = 3000;
  const AlphaResult x = computeAlpha(arm, all), y = computeAlpha(arm, all);
  EXPECT_EQ(x.lower, y.lower);
  EXPECT_EQ(x.upper, y.upper);
  EXPECT_EQ(x.argmax, y.argmax);
}

TEST(AlphaOptimization, ImprovesOnSamplingAndFindsTheMaximum) {
  const Arm arm = loadData("tests/data/6r.yaml");
  AlphaOptions o;
  o.method = AlphaOptions::Method::sampling;
  o.samples = 2000;
  const AlphaResult sampled = computeAlpha(arm, o);
  o.method = AlphaOptions::Method::optimization;
  const AlphaResult optimized = computeAlpha(arm, o);
  EXPECT_GE(optimized.lower, sampled.lower);
  EXPECT_FALSE(optimized.certified);
  // On the torus the true α is the crest of every term (alpha_planar.hpp); the test knows it as
  // the norm at φ_j = π/2 − atan2(C_j, A_j), found here by its own compass search instead.
  const test::Reference brute = test::compassSearch(arm, optimized.argmax, domainLower(arm) * 4, domainUpper(arm) * 4);
  EXPECT_NEAR(optimized.lower, brute.value, 1e-9 * brute.value);
  EXPECT_GT(optimized.lower, sampled.lower * (1 + 1e-6));  // 2000 samples in 6-D miss the top
}

// --- Results print themselves -------------------------------------------------------------------

TEST(AlphaResult, JsonCarriesTheSpecKeys) {
  const AlphaResult r = computeAlpha(loadData("arms/seed-3r.yaml"), AlphaOptions{});
  const nlohmann::json j = r.toJson();
  for (const char* key : {"lower", "upper", "argmax", "method", "evaluations", "seconds"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["method"], "all");
  EXPECT_EQ(j["argmax"].size(), 3u);
  EXPECT_GT(j["evaluations"].get<long>(), 20000);
  EXPECT_TRUE(j["details"].contains("sampling"));
  EXPECT_TRUE(j["details"].contains("optimization"));
  EXPECT_TRUE(j["details"].contains("certified"));
  EXPECT_NE(r.briefReport().find("α ∈ ["), std::string::npos);
  EXPECT_NE(r.fullReport().find("certified:"), std::string::npos);
}

}  // namespace
}  // namespace ejtune
