// The Hessian enclosure (spatial_gravity.hpp) is what a certified α rests on: every sampled
// ∂g/∂q in a box must lie in center ± radius, the radius must shrink linearly with the box, and
// its excess over the sampled range quadratically (a first-order-exact Taylor form).
#include <gtest/gtest.h>

#include "model/arm_file.hpp"
#include "model/spatial_arm.hpp"
#include "tests/spatial_test_chains.hpp"

namespace ejtune {
namespace {

struct Box {
  Eigen::VectorXd lower, upper;
};

Box boxAround(const Eigen::VectorXd& q, double half_width) {
  return {q.array() - half_width, q.array() + half_width};
}

// Entrywise range of ∂g/∂q over samples of the box: corners-and-interior random points.
struct SampledRange {
  Eigen::MatrixXd low, high;
};

SampledRange sampleRange(const RigidBodyModel& model, const Box& box, int samples, std::mt19937& rng) {
  const int n = model.dof();
  SampledRange range{Eigen::MatrixXd::Constant(n, n, INFINITY), Eigen::MatrixXd::Constant(n, n, -INFINITY)};
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd G(n, n);
  for (int s = 0; s < samples; ++s) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const double t = s % 4 == 0 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);  // some corners
      q[i] = box.lower[i] + t * (box.upper[i] - box.lower[i]);
    }
    model.gravityJacobian(q, G);
    range.low = range.low.cwiseMin(G);
    range.high = range.high.cwiseMax(G);
  }
  return range;
}

void expectEncloses(const RigidBodyModel& model, const Box& box, int samples, std::mt19937& rng) {
  const int n = model.dof();
  Eigen::MatrixXd center(n, n), radius(n, n);
  ASSERT_TRUE(model.gravityJacobianEnclosure(box.lower, box.upper, center, radius));
  EXPECT_TRUE((radius.array() >= 0).all());
  EXPECT_LT((center - center.transpose()).norm(), 1e-12 * (1 + center.norm()));
  const SampledRange range = sampleRange(model, box, samples, rng);
  EXPECT_TRUE(((range.low - center).array() >= -radius.array()).all())
      << "low\n" << range.low << "\ncenter\n" << center << "\nradius\n" << radius;
  EXPECT_TRUE(((range.high - center).array() <= radius.array()).all())
      << "high\n" << range.high << "\ncenter\n" << center << "\nradius\n" << radius;
}

TEST(SpatialEnclosure, ContainsEverySampleOfRandomChains) {
  std::mt19937 rng(11);
  for (int n : {1, 2, 4, 7}) {
    const SpatialArm arm(testing::randomChain(n, 100u + n));
    for (double w : {1e-3, 0.05, 0.3, 1.0, 3.2}) {
      for (int trial = 0; trial < 5; ++trial)
        expectEncloses(arm, boxAround(testing::randomConfiguration(n, rng), w), 400, rng);
    }
  }
}

class IiwaEnclosure : public ::testing::Test {
 protected:
  void SetUp() override {
    arm = loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/arms/iiwa7.yaml");
    n = arm.dof();
  }
  Arm arm;
  int n = 0;
};

TEST_F(IiwaEnclosure, ContainsEverySampleOfBoxesInTheJointLimits) {
  std::mt19937 rng(12);
  ASSERT_TRUE(arm.limits.has_value());
  expectEncloses(*arm.rigid, {arm.limits->lower, arm.limits->upper}, 4000, rng);
  for (double w : {1e-3, 0.01, 0.1, 0.5})
    for (int trial = 0; trial < 20; ++trial)
      expectEncloses(*arm.rigid, boxAround(testing::randomConfiguration(n, rng, 2.0), w), 300, rng);
}

TEST_F(IiwaEnclosure, RadiusShrinksLinearlyAndItsExcessQuadratically) {
  // For half-width ε: radius ≈ ε Σ_j |∂G/∂q_j| (the true half-range to first order), so
  // radius/ε tends to a constant, and radius − sampled half-range = O(ε²).
  std::mt19937 rng(13);
  const Eigen::VectorXd q = testing::randomConfiguration(n, rng, 1.5);
  double previous_excess = NAN;
  double previous_slope = NAN;
  for (double eps : {0.04, 0.02, 0.01, 0.005}) {
    const Box box = boxAround(q, eps);
    Eigen::MatrixXd center(n, n), radius(n, n);
    arm.rigid->gravityJacobianEnclosure(box.lower, box.upper, center, radius);
    // The sampled range's half-width is a lower bound on the true one; with corners included
    // and a near-linear G on small boxes it is close to it.
    const SampledRange range = sampleRange(*arm.rigid, box, 4000, rng);
    const Eigen::MatrixXd half = 0.5 * (range.high - range.low);
    const double excess = (radius - half).maxCoeff();
    const double slope = radius.maxCoeff() / eps;
    if (!std::isnan(previous_excess)) {
      EXPECT_LT(excess, 0.35 * previous_excess) << "eps = " << eps;  // ~¼ for O(ε²)
      EXPECT_NEAR(slope, previous_slope, 0.1 * previous_slope) << "eps = " << eps;
    }
    previous_excess = excess;
    previous_slope = slope;
  }
}

TEST_F(IiwaEnclosure, FirstJointAboutTheVerticalHasNoGravityTerms) {
  // joint_1 turns about the base's z axis: U does not depend on q_1, so row and column 1 of
  // ∂g/∂q vanish on every box, and the enclosure knows it.
  std::mt19937 rng(14);
  const Box box = boxAround(testing::randomConfiguration(n, rng, 2.0), 0.3);
  Eigen::MatrixXd center(n, n), radius(n, n);
  arm.rigid->gravityJacobianEnclosure(box.lower, box.upper, center, radius);
  EXPECT_LT(radius.row(0).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(center.row(0).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
}  // namespace ejtune
