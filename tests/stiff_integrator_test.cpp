// Stiff runs (issue 25) against truths computed without the simulator: the Prothero–Robinson
// equation y' = λ(y − sin t) + cos t, whose solution from y(0) = 0 is sin t for every λ; a linear
// one-link arm whose exact motion is the matrix exponential of its 4 × 4 system, written here
// from the equations of motion; the elastic frequency √(K (1/J + 1/B)) of that arm; and the
// stability interval of Odeint's RKF78 on y' = iy.
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "analysis/integrator.hpp"
#include "analysis/pd_controller.hpp"
#include "analysis/rosenbrock_stepper.hpp"
#include "analysis/simulator.hpp"
#include "analysis/stiffness.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune {
namespace {

TEST(Rosenbrock4, FollowsProtheroRobinsonAtAStiffnessNoExplicitStepperCouldTake) {
  constexpr double lambda = -1e8;  // an explicit stepper: ≥ 4e8 steps a second
  const OdeSystem system = [](const OdeState& y, OdeState& dy, double t) {
    dy[0] = lambda * (y[0] - std::sin(t)) + std::cos(t);
  };
  Rosenbrock4Stepper stepper(1e-8, 1e-8);
  OdeState y{0.0};
  double t = 0.0, dt = 1e-3;
  long steps = 0;
  stepper.restart(system, y, t);
  while (t < 10.0 - 1e-12) {
    dt = std::min(dt, 10.0 - t);
    if (stepper.tryStep(system, y, t, dt)) ++steps;
    ASSERT_LT(steps, 100000);
  }
  EXPECT_NEAR(y[0], std::sin(10.0), 1e-7);
  EXPECT_LT(steps, 5000);  // accuracy for sin t sets the step, not λ
}

// One step of h from x0 (tolerances so loose that it is accepted): the growth |R(hλ)|.
double growth(const OdeSystem& system, OdeState x, double h) {
  auto stepper = makeStepper(Integrator::rkf78, 1e10, 1e10);
  double t = 0.0, dt = h;
  EXPECT_TRUE(stepper->tryStep(system, x, t, dt));
  double norm = 0.0;
  for (double v : x) norm += v * v;
  return std::sqrt(norm);
}

TEST(Rkf78, StabilityIntervalsOnTheImaginaryAndRealAxes) {
  // y' = iy as a rotation of (x0, x1), y' = −y: one step multiplies the radius by |R(hλ)|.
  const OdeSystem rotation = [](const OdeState& x, OdeState& dx, double) {
    dx[0] = -x[1];
    dx[1] = x[0];
  };
  const OdeSystem decay = [](const OdeState& x, OdeState& dx, double) { dx[0] = -x[0]; };
  for (double h : {0.5, 1.0, 2.0, 2.2, kRkf78ImaginaryBound - 0.02})
    EXPECT_LE(growth(rotation, {1.0, 0.0}, h), 1.0) << "h = " << h;
  EXPECT_GT(growth(rotation, {1.0, 0.0}, kRkf78ImaginaryBound + 0.03), 1.0);
  for (double h : {0.5, 2.0, 4.0, kRkf78RealBound - 0.01}) EXPECT_LE(growth(decay, {1.0}, h), 1.0) << "h = " << h;
  EXPECT_GT(growth(decay, {1.0}, kRkf78RealBound + 0.02), 1.0);
}

// One link without gravity, inertia J about its joint, spring K to a rotor B, a PD on the rotor:
// J q̈ = K(θ − q), B θ̈ = K(q − θ) + k(θ_d − θ) − K_D θ̇, k = K_P/β. With K_D/B = 1e6 /s its
// motor mode is stiff and damped; the motor creeps towards θ_d at k/K_D.
struct OneLink {
  double J = 1e-3, B = 0.01, K = 5000.0, k = 1000.0, KD = 1e4, theta_d = 0.1;

  Arm arm() const {
    const double length = 0.1, mass = 0.3, inertia_com = J - mass * 0.05 * 0.05;
    return makePlanarArm("one-link", {{length, mass, 0.05, 0.0, inertia_com}}, 0.0, Eigen::VectorXd::Constant(1, K),
                         Eigen::VectorXd::Constant(1, B));
  }
  // x = [q, θ, q̇, θ̇]: ẋ = A x + b.
  Eigen::Matrix4d A() const {
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    a(0, 2) = a(1, 3) = 1.0;
    a(2, 0) = -K / J, a(2, 1) = K / J;
    a(3, 0) = K / B, a(3, 1) = -(K + k) / B, a(3, 3) = -KD / B;
    return a;
  }
  Eigen::Vector4d b() const { return Eigen::Vector4d(0, 0, 0, k * theta_d / B); }
  Eigen::Vector4d exact(double t) const {  // x(0) = 0: x(t) = (e^{At} − I) A⁻¹ b
    const Eigen::Matrix4d a = A();
    const Eigen::Vector4d particular = a.fullPivLu().solve(b());
    return (a * t).exp() * particular - particular;
  }
};

SimulationResult runOneLink(const OneLink& link, double duration, Integrator integrator, bool choose,
                            long max_steps = 20'000'000) {
  const ElasticJointPlant plant(link.arm(), DriveModel::reduced);
  const IterativeGains gains{Eigen::VectorXd::Constant(1, link.k), Eigen::VectorXd::Constant(1, link.KD), 1.0};
  PdController controller(gains, Eigen::VectorXd::Constant(1, link.theta_d));
  SimulationOptions options;
  options.duration = duration;
  options.integrator = integrator;
  options.choose_stiff_integrator = choose;
  options.max_steps = max_steps;
  return simulate(plant, controller, Eigen::Vector4d::Zero(), Eigen::VectorXd::Constant(1, link.theta_d), options);
}

TEST(StiffRuns, ADampedStiffModeGoesToRosenbrock4AndFollowsTheExactMotion) {
  const OneLink link;
  const SimulationResult r = runOneLink(link, 1.0, Integrator::rkf78, true);
  EXPECT_EQ(r.integrator, "rosenbrock4");
  ASSERT_TRUE(r.stiffness);
  // The fastest eigenvalue of A is the motor's damping rate, −K_D/B to first order.
  EXPECT_NEAR(r.stiffness->spectral_radius, link.KD / link.B, 1e-3 * link.KD / link.B);
  EXPECT_TRUE(r.stiffness->damped());
  EXPECT_NE(r.stiffness->cause().find("joint 1's motor"), std::string::npos) << r.stiffness->cause();
  EXPECT_NEAR(r.stiffness->explicit_steps, 1.0 * link.KD / link.B / kRkf78RealBound, 1e-3 * 2e5);
  const Eigen::Vector4d exact = link.exact(1.0);
  EXPECT_NEAR(r.final_q[0], exact[0], 1e-8);
  EXPECT_NEAR(r.final_theta[0], exact[1], 1e-8);
  EXPECT_GT(exact[0], 0.005);  // it moved: 0.1 (1 − e^{−k t/K_D}) ≈ 0.0095 rad
  EXPECT_LT(r.steps, r.stiffness->explicit_steps / 4);  // the explicit stepper's least: 2e5
}

TEST(StiffRuns, TheExplicitStepperAgreesWhereTheUserAsksForIt) {
  const OneLink link;
  const SimulationResult r = runOneLink(link, 0.2, Integrator::rkf78, false);
  EXPECT_EQ(r.integrator, "rkf78");
  EXPECT_FALSE(r.refused);
  const Eigen::Vector4d exact = link.exact(0.2);
  EXPECT_NEAR(r.final_q[0], exact[0], 1e-8);
  EXPECT_GT(r.steps, 0.9 * 0.2 * link.KD / link.B / kRkf78RealBound);  // stability-bound, as estimated
}

TEST(StiffRuns, AnExplicitRunPastItsBudgetIsRefusedUpFrontNamingTheJoint) {
  const OneLink link;  // 2e5 explicit steps for 1 s, against a budget of 1e5
  const SimulationResult r = runOneLink(link, 1.0, Integrator::rkf78, false, 100'000);
  EXPECT_TRUE(r.refused);
  EXPECT_TRUE(r.budget_cut);
  EXPECT_LE(r.steps, kRefusalProbeSteps);  // the probe, not the budget
  EXPECT_LT(r.final_time, 0.01);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.stop_reason.find("joint 1's motor"), std::string::npos) << r.stop_reason;
  EXPECT_NE(r.stop_reason.find("the PD's K_D,"), std::string::npos) << r.stop_reason;
}

// Absurd gains blow up in their first steps: that is their result, not a refusal.
TEST(StiffRuns, ARunThatBlowsUpWithinTheProbeIsDivergedNotRefused) {
  OneLink link;
  link.k = 1e15, link.KD = 0.0;  // the PD's own loop at √(k/B) = 3e8 rad/s, 4 rad from its target
  link.theta_d = 4.0;
  const SimulationResult r = runOneLink(link, 5.0, Integrator::rkf78, true);
  EXPECT_TRUE(r.diverged);
  EXPECT_FALSE(r.refused);
  ASSERT_TRUE(r.stiffness);
  EXPECT_NE(r.stiffness->cause().find("the PD's K_P/β"), std::string::npos) << r.stiffness->cause();
}

TEST(StiffRuns, AnOscillatingStiffModeStaysExplicitAndIsMeasuredAtItsFrequency) {
  OneLink link;
  link.K = 1e9, link.B = 1.0, link.k = 0.0, link.KD = 0.0;  // no PD: the free spring–rotor pair
  const SimulationResult r = runOneLink(link, 1e-3, Integrator::rkf78, true);
  EXPECT_EQ(r.integrator, "rkf78");  // the oscillation is motion: an implicit stepper follows it too
  ASSERT_TRUE(r.stiffness);
  EXPECT_FALSE(r.stiffness->damped());
  const double omega = std::sqrt(link.K * (1.0 / link.J + 1.0 / link.B));
  EXPECT_NEAR(r.stiffness->spectral_radius, omega, 1e-4 * omega);
  EXPECT_NE(r.stiffness->cause().find("K_1 = 1e+09 Nm/rad"), std::string::npos) << r.stiffness->cause();
}

TEST(StiffRuns, AnArmThatIsNotStiffKeepsItsIntegratorAndSaysNothing) {
  OneLink link;
  link.B = 0.5, link.KD = 10.0;  // rates of 20 /s and an elastic mode at 2 240 rad/s: 930 steps a second
  const SimulationResult r = runOneLink(link, 0.1, Integrator::dop853, true);
  EXPECT_EQ(r.integrator, "dop853");
  EXPECT_FALSE(r.stiffness);
}

}  // namespace
}  // namespace ejtune
