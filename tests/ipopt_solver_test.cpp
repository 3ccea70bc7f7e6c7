// Ipopt behind the plug-in boundary (tuner/dense_nlp.hpp): on Rosenbrock's function, whose
// minimum is (1, 1) in closed form, it converges there; and DenseNlp::keepGoing stops it after
// the iteration that asked (Ctrl-C in stage 1), with the point it had.
#include "tuner/dense_nlp.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using ejtune::DenseNlp;
using ejtune::IpoptSettings;

// f = (1 − x)² + 100 (y − x²)², in the box [−2, 2]², one constraint x + y ≤ 10 (inactive).
class Rosenbrock final : public DenseNlp {
 public:
  explicit Rosenbrock(int stop_after) : stop_after_(stop_after) {}
  int variables() const override { return 2; }
  int constraints() const override { return 1; }
  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    xl[0] = xl[1] = -2.0;
    xu[0] = xu[1] = 2.0;
    gl[0] = -ejtune::kNlpInfinity;
    gu[0] = 10.0;
  }
  void start(double* x) const override { x[0] = -1.2, x[1] = 1.0; }
  bool objective(const double* x, double& f) override {
    f = (1 - x[0]) * (1 - x[0]) + 100 * (x[1] - x[0] * x[0]) * (x[1] - x[0] * x[0]);
    return true;
  }
  bool gradient(const double* x, double* g) override {
    g[0] = -2 * (1 - x[0]) - 400 * x[0] * (x[1] - x[0] * x[0]);
    g[1] = 200 * (x[1] - x[0] * x[0]);
    return true;
  }
  void constraintValues(const double* x, double* g) override { g[0] = x[0] + x[1]; }
  void jacobian(const double*, double* j) override { j[0] = j[1] = 1.0; }
  bool keepGoing() override { return ++asked_ <= stop_after_; }
  int asked_ = 0;

 private:
  int stop_after_;
};

TEST(IpoptSolver, FindsRosenbrocksMinimumAtOneOne) {
  Rosenbrock nlp(1 << 30);
  IpoptSettings settings;
  settings.max_iterations = 500;
  settings.tolerance = 1e-10;
  const auto outcome = ejtune::solveWithIpopt(nlp, settings);
  ASSERT_TRUE(outcome.initialized) << outcome.status;
  EXPECT_EQ(outcome.status, "success");
  ASSERT_EQ(outcome.x.size(), 2u);
  EXPECT_NEAR(outcome.x[0], 1.0, 1e-5);
  EXPECT_NEAR(outcome.x[1], 1.0, 1e-5);
}

TEST(IpoptSolver, KeepGoingFalseStopsAfterThatIteration) {
  Rosenbrock nlp(3);  // iterations 0..2 go on, the 4th question stops
  IpoptSettings settings;
  settings.max_iterations = 500;
  const auto outcome = ejtune::solveWithIpopt(nlp, settings);
  ASSERT_TRUE(outcome.initialized) << outcome.status;
  EXPECT_EQ(outcome.status, "stopped (interrupted)");
  EXPECT_EQ(nlp.asked_, 4);
  ASSERT_EQ(outcome.x.size(), 2u);  // the point it had, far from (1, 1) after 3 iterations
  EXPECT_GT(std::abs(outcome.x[0] - 1.0) + std::abs(outcome.x[1] - 1.0), 1e-2);
}

}  // namespace
