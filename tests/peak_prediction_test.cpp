// Stage 1's peak prediction (tuner/peak_prediction.hpp): the closed form of a single link on its
// cubic, and the stiff limit, where the full elastic simulation follows the rigid prediction.
#include <gtest/gtest.h>

#include <cmath>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "tuner/peak_prediction.hpp"

namespace ejtune {
namespace {

TEST(PeakPrediction, OneLinkWithoutGravityIsTheCubicsClosedForm) {
  // One link, inertia I about its joint, rotor B, no gravity, a move of Δ in S seconds: the cubic
  // peaks at 1.5 Δ/S in speed and 6 Δ/S² in acceleration (at its ends), so the spring carries
  // I·6Δ/S² and the motor (B + I)·6Δ/S².
  const double K = 5000.0, B = 0.5, I = 0.25 + 3.0 * 0.5 * 0.5, delta = 1.2, S = 2.0;
  const Arm arm = makePlanarArm("free-1r", {{1.0, 3.0, 0.5, 0.0, 0.25}}, 0.0, Eigen::VectorXd::Constant(1, K),
                                Eigen::VectorXd::Constant(1, B));
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  Scenario s;
  s.q0 = Eigen::VectorXd::Zero(1);
  s.qd = Eigen::VectorXd::Constant(1, delta);
  Candidate c{Eigen::VectorXd::Constant(1, K), Eigen::VectorXd::Constant(1, 10.0), {}, S, {}};
  const PredictedPeaks p = predictPeaks(plant, s, c);
  EXPECT_NEAR(p.speed[0], 1.5 * delta / S, 1e-12);
  EXPECT_NEAR(p.spring_torque[0], I * 6.0 * delta / (S * S), 1e-12);
  EXPECT_NEAR(p.torque[0], (B + I) * 6.0 * delta / (S * S), 1e-12);
  EXPECT_DOUBLE_EQ(p.first_ramp, S);
  // With a ramp speed V below 1.5 Δ/S the ramp stretches to 1.5 Δ/V and the speed peaks at V.
  c.ramp_speed = Eigen::VectorXd::Constant(1, 0.3);
  const PredictedPeaks slow = predictPeaks(plant, s, c);
  EXPECT_NEAR(slow.first_ramp, 1.5 * delta / 0.3, 1e-12);
  EXPECT_NEAR(slow.speed[0], 0.3, 1e-12);
  // A step: the PD's jump K_P' Δ.
  c.ramp = 0.0;
  c.ramp_speed.resize(0);
  EXPECT_NEAR(predictPeaks(plant, s, c).torque[0], K * delta, 1e-9);
}

TEST(PeakPrediction, TheStiffSeedArmFollowsTheRigidPrediction) {
  // K → ∞ (the seed's high stiffness × 100) with a stiff, damped motor loop and a slow ramp: the
  // full elastic run tracks the reference closely, so its first-iteration peaks approach the
  // rigid prediction (the gravity sag of the first iteration, u_0 = 0, moves them a few %).
  Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  arm = arm.withStiffness(100.0 * arm.drives.stiffness);
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  Scenario s;
  s.q0 = Eigen::Vector3d(-M_PI / 2, 0, 0);
  s.qd = Eigen::Vector3d(M_PI / 4, 0, M_PI / 2);
  const Eigen::VectorXd kp_over_beta = Eigen::Vector3d::Constant(2e6);
  const Eigen::VectorXd kd = (2.0 * (kp_over_beta.array() * 1.0).sqrt()).matrix();  // critically damped rotor
  Candidate c{kp_over_beta, kd, {}, 4.0, {}};
  const PredictedPeaks p = predictPeaks(plant, s, c);
  IterativeController controller({kp_over_beta, kd, 1.0}, s.qd, c.ramp);
  SimulationOptions options;
  options.duration = 4.0;  // the first iteration's ramp
  options.trigger.period = 10.0;
  options.absolute_tolerance = options.relative_tolerance = 1e-8;
  options.max_step = 0.01;
  const SimulationResult r = simulate(plant, controller, plant.restingState(s.q0), s.qd, options);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.peak_speed[j], p.speed[j], 0.02 * p.speed.maxCoeff()) << j;
    EXPECT_NEAR(r.peak_spring_torque[j], p.spring_torque[j], 0.03 * p.spring_torque.maxCoeff()) << j;
    EXPECT_NEAR(r.peak_demanded_torque[j], p.torque[j], 0.03 * p.torque.maxCoeff()) << j;
  }
}

}  // namespace
}  // namespace ejtune
