// Actuator limits (SPEC §2 "Actuator limits", §9): read from arm files and URDF <limit>, measured
// by the simulator against closed forms, and the speed-limited ramp (SPEC §2 "Speed-limited ramp").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "controller/iterative_controller.hpp"
#include "analysis/simulator.hpp"
#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"
#include "model/input_error.hpp"

namespace ejtune {
namespace {

const char* const kPath = "somewhere/limits-arm.yaml";

std::string twoLinkArm(const std::string& joint_lines) {
  return "links:\n  - {length: 1.0, mass: 10.0}\n  - {length: 0.8, mass: 7.5}\n"
         "joints:\n  stiffness: [100, 200]\n  rotor_inertia: [1, 1]\n" +
         joint_lines;
}

// ---- arm files ---------------------------------------------------------------------------

TEST(ActuatorLimits, ArmFileFieldsAreRead) {
  const Arm arm = parseArmYaml(twoLinkArm("  torque_limit: [200, 100]\n  speed_limit: [1.5, 2.5]\n"
                                          "  spring_torque_limit: [300, 150]\n"),
                               kPath);
  EXPECT_EQ(arm.actuator_limits.torque, Eigen::Vector2d(200, 100));
  EXPECT_EQ(arm.actuator_limits.speed, Eigen::Vector2d(1.5, 2.5));
  EXPECT_EQ(arm.actuator_limits.spring_torque, Eigen::Vector2d(300, 150));
  EXPECT_FALSE(parseArmYaml(twoLinkArm(""), kPath).actuator_limits.any());
}

TEST(ActuatorLimits, BadValuesNameFileLineAndField) {
  struct Case {
    std::string line, field;
  };
  // Line 7 is the first joints line after rotor_inertia.
  const std::vector<Case> cases = {
      {"  torque_limit: [200, 0]", "joints.torque_limit[1]"},
      {"  torque_limit: [-1, 100]", "joints.torque_limit[0]"},
      {"  torque_limit: [200]", "joints.torque_limit"},
      {"  speed_limit: [.nan, 1]", "joints.speed_limit[0]"},
      {"  speed_limit: [1, .inf]", "joints.speed_limit[1]"},
      {"  speed_limit: fast", "joints.speed_limit"},
      {"  spring_torque_limit: [300, -150]", "joints.spring_torque_limit[1]"},
      {"  spring_torque_limit: [1, 2, 3]", "joints.spring_torque_limit"},
  };
  for (const Case& c : cases) {
    try {
      parseArmYaml(twoLinkArm(c.line + "\n"), kPath);
      ADD_FAILURE() << "accepted: " << c.line;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), kPath) << c.line;
      EXPECT_EQ(e.line(), 7) << c.line;
      EXPECT_EQ(e.field(), c.field) << c.line;
    }
  }
}

// A two-joint URDF written here: joint a with effort and velocity, joint b continuous (no limit).
std::string writeUrdf(const std::string& dir) {
  const std::string path = dir + "/two.urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit effort="55" lower="-2" upper="2" velocity="1.25"/></joint>
  <link name="l1"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial></link>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 1 0"/></joint>
  <link name="l2"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
</robot>
)";
  return path;
}

TEST(ActuatorLimits, UrdfLimitsAreTheDefaultAndTheArmFileOverrides) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("ejtune_limits_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  writeUrdf(dir);
  const std::string head = "kind: urdf\nurdf: two.urdf\njoints:\n  stiffness: [100, 200]\n  rotor_inertia: [1, 1]\n";
  std::ofstream(dir + "/from-urdf.yaml") << head;
  std::ofstream(dir + "/override.yaml") << head << "  torque_limit: [20, 10]\n";
  const Arm from_urdf = loadArmFile(dir + "/from-urdf.yaml");
  ASSERT_EQ(from_urdf.actuator_limits.torque.size(), 2);
  EXPECT_EQ(from_urdf.actuator_limits.torque[0], 55.0);
  EXPECT_TRUE(std::isinf(from_urdf.actuator_limits.torque[1]));  // a continuous joint: no limit
  EXPECT_EQ(from_urdf.actuator_limits.speed[0], 1.25);
  EXPECT_TRUE(std::isinf(from_urdf.actuator_limits.speed[1]));
  EXPECT_EQ(from_urdf.actuator_limits.spring_torque.size(), 0);
  const Arm overridden = loadArmFile(dir + "/override.yaml");
  EXPECT_EQ(overridden.actuator_limits.torque, Eigen::Vector2d(20, 10));
  EXPECT_EQ(overridden.actuator_limits.speed[0], 1.25);  // the URDF's, not overridden
  std::filesystem::remove_all(dir);
}

TEST(ActuatorLimits, BundledIiwaCarriesThePublishedLimits) {
  // KUKA's LBR iiwa 7 R800 data sheet: 176, 176, 110, 110, 110, 40, 40 Nm and
  // 98, 98, 100, 130, 140, 180, 180 °/s (the numbers the URDF's notice cites).
  const Arm iiwa = loadArmFile(EJTUNE_SOURCE_DIR "/arms/iiwa7.yaml");
  const double torque[] = {176, 176, 110, 110, 110, 40, 40};
  const double degrees[] = {98, 98, 100, 130, 140, 180, 180};
  ASSERT_EQ(iiwa.actuator_limits.torque.size(), 7);
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(iiwa.actuator_limits.torque[i], torque[i]);
    EXPECT_NEAR(iiwa.actuator_limits.speed[i], degrees[i] * M_PI / 180.0, 1e-6);
  }
}

// ---- the simulator's peaks ----------------------------------------------------------------

// One link in a plane without gravity: the link of inertia I about its joint, the rotor B,
// the spring K between them. Nothing else acts.
Arm freeOscillator(double K, double B) {
  return makePlanarArm("free-1r", {{1.0, 3.0, 0.5, 0.0, 0.25}}, 0.0, Eigen::VectorXd::Constant(1, K),
                       Eigen::VectorXd::Constant(1, B));
}

// u(t) = slope · t, whatever the state.
class RampTorque final : public Controller {
 public:
  explicit RampTorque(double slope) : slope_(slope) {}
  std::string name() const override { return "ramp-torque"; }
  void start(double, const double*) override {}
  void torque(double t, const double*, const double*, double* u) const override { u[0] = slope_ * t; }

 private:
  double slope_;
};

TEST(ActuatorLimits, PeakSpeedAndSpringTorqueOfAFreeOscillationMatchTheClosedForm) {
  // Released at rest with the spring deflected by δ0 and u = 0: the momentum I q̇ + B θ̇ stays 0,
  // so δ = θ − q oscillates harmonically with ω² = K (1/I + 1/B) and amplitude δ0; the spring
  // torque peaks at K δ0 and the link speed at (B/(I + B)) ω δ0.
  const double K = 400.0, B = 2.0, delta0 = 0.05;
  const Arm arm = freeOscillator(K, B);
  const double I = 0.25 + 3.0 * 0.5 * 0.5;  // about the joint
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  x0[1] = delta0;
  RampTorque none(0.0);
  SimulationOptions options;
  options.duration = 2.0;
  options.max_step = 1e-3;  // samples every 1 ms: the peaks are resolved to (ω·1 ms)² / 2 ≈ 1e-4
  options.speed_limit = Eigen::VectorXd::Constant(1, 10.0);
  options.spring_torque_limit = Eigen::VectorXd::Constant(1, 1000.0);
  const SimulationResult r = simulate(plant, none, x0, Eigen::VectorXd::Zero(1), options);
  const double omega = std::sqrt(K * (1.0 / I + 1.0 / B));
  EXPECT_NEAR(r.peak_spring_torque[0], K * delta0, 1e-4 * K * delta0);
  EXPECT_NEAR(r.peak_speed[0], B / (I + B) * omega * delta0, 1e-4 * omega * delta0);
  EXPECT_TRUE(r.withinLimits());
  EXPECT_EQ(r.saturated_time[0], 0.0);

  // A spring-torque limit below K δ0 is broken at once, at t = 0.
  options.spring_torque_limit[0] = 0.5 * K * delta0;
  const SimulationResult broken = simulate(plant, none, x0, Eigen::VectorXd::Zero(1), options);
  EXPECT_FALSE(broken.withinLimits());
  EXPECT_EQ(broken.limit_exceeded, "spring torque limit of joint 1");
  EXPECT_EQ(*broken.limit_exceeded_time, 0.0);
}

TEST(ActuatorLimits, SaturatedTimeOfARisingTorque) {
  // u = c t against a limit L: saturated from L/c to the end of the horizon, the applied peak is L.
  const double c = 10.0, L = 4.0, horizon = 2.0;
  const ElasticJointPlant plant(freeOscillator(400.0, 2.0), DriveModel::reduced);
  RampTorque rising(c);
  SimulationOptions options;
  options.duration = horizon;
  options.max_step = 1e-3;
  options.torque_limit = Eigen::VectorXd::Constant(1, L);
  const SimulationResult r = simulate(plant, rising, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(1), options);
  EXPECT_NEAR(r.saturated_time[0], horizon - L / c, 1e-3);  // to one step
  EXPECT_DOUBLE_EQ(r.peak_torque[0], L);
  EXPECT_NEAR(r.peak_demanded_torque[0], c * horizon, 1e-9);
  EXPECT_EQ(r.limit_exceeded, "torque limit of joint 1");
  EXPECT_NEAR(*r.limit_exceeded_time, L / c, 1e-3);
}

// ---- the speed-limited ramp ----------------------------------------------------------------

// θ_ref(t) read off the controller: with K_D = 0, u_{i−1} = 0 and θ = 0, u = K_P' θ_ref.
Eigen::VectorXd reference(const IterativeController& c, double t, double kp_over_beta, int n) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4 * n), u(n);
  c.torque(t, x.data(), nullptr, u.data());
  return u / kp_over_beta;
}

TEST(ActuatorLimits, SpeedLimitedRampNeverExceedsItsSpeed) {
  const int n = 2;
  const Eigen::Vector2d qd(1.2, -0.3), V(0.8, 0.1);
  const double kp = 50.0;
  IterativeController c({Eigen::Vector2d::Constant(kp), Eigen::Vector2d::Zero(), 1.0}, qd, 0.5, V);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4 * n);
  c.start(0.0, x0.data());
  // Joint 1 moves 1.2 rad at ≤ 0.8 rad/s, joint 2 0.3 rad at ≤ 0.1 rad/s: joint 2 needs the
  // longer ramp, 1.5 · 0.3 / 0.1 = 4.5 s (the cubic's peak speed is 1.5 Δ/S).
  const double S = 1.5 * 0.3 / 0.1;
  EXPECT_NEAR(c.currentRamp(), S, 1e-12);
  EXPECT_NEAR(c.iterationStretch(), S - 0.5, 1e-12);
  // The reference's speed, by central differences, peaks at V_2 on joint 2 (and below V_1 on 1).
  double peak1 = 0.0, peak2 = 0.0;
  const double h = 1e-4;
  for (double t = h; t < S + 1.0; t += 0.01) {
    const Eigen::VectorXd v = (reference(c, t + h, kp, n) - reference(c, t - h, kp, n)) / (2 * h);
    peak1 = std::max(peak1, std::abs(v[0])), peak2 = std::max(peak2, std::abs(v[1]));
  }
  EXPECT_NEAR(peak2, 0.1, 1e-6);
  EXPECT_LT(peak1, 0.8);
  EXPECT_NEAR(peak1, 1.5 * 1.2 / S, 1e-6);
  // At the end of the ramp the reference has arrived.
  EXPECT_LT((reference(c, S + 0.1, kp, n) - qd).norm(), 1e-12);
}

TEST(ActuatorLimits, ASmallMoveKeepsTheNominalRamp) {
  IterativeController c({Eigen::VectorXd::Constant(1, 50.0), Eigen::VectorXd::Zero(1), 1.0},
                        Eigen::VectorXd::Constant(1, 0.01), 0.5, Eigen::VectorXd::Constant(1, 1.0));
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(4);
  c.start(0.0, x0.data());
  EXPECT_EQ(c.currentRamp(), 0.5);  // 1.5 · 0.01 / 1 = 0.015 s < S
  EXPECT_EQ(c.iterationStretch(), 0.0);
}

TEST(ActuatorLimits, TheTimerWaitsForAStretchedRamp) {
  // Seed arm, timer T = 3 s, ramp S = 0.5 s at most 1 rad/s: the first move (joint 1: 3π/4
  // from the resting θ0 = q0 + K⁻¹g(q0)) is stretched, and the first update comes
  // T + (S_1 − S) into the run; the later ones, small corrections, T apart.
  const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2), V = Eigen::Vector3d::Constant(1.0);
  const Eigen::VectorXd x0 = plant.restingState(q0);
  const Eigen::VectorXd theta0 = x0.segment(3, 3);
  const double S1 = 1.5 * (qd - theta0).cwiseAbs().maxCoeff() / 1.0;
  IterativeController c({Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47}, qd, 0.5, V);
  SimulationOptions options;
  options.duration = 14.0;
  options.trigger.period = 3.0;
  const SimulationResult r = simulate(plant, c, x0, qd, options);
  ASSERT_GE(r.updates.size(), 2u);
  EXPECT_NEAR(r.updates[0].time, 3.0 + (S1 - 0.5), 1e-9);
  EXPECT_NEAR(r.updates[1].time - r.updates[0].time, 3.0, 1e-9);  // a small correction: not stretched
}

TEST(ActuatorLimits, StopOnLimitEndsTheRunWithTheIterationThatBrokeIt) {
  const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  const ElasticJointPlant plant(arm, DriveModel::reduced);
  const Eigen::Vector3d q0(-M_PI / 2, 0, 0), qd(M_PI / 4, 0, M_PI / 2);
  IterativeController c({Eigen::Vector3d(600, 500, 400), Eigen::Vector3d::Constant(200), 0.47}, qd);
  SimulationOptions options;
  options.duration = 12.0;
  options.torque_limit = Eigen::Vector3d::Constant(1000.0);  // the step asks for ~3000 Nm at once
  options.stop_on_limit = true;
  const SimulationResult r = simulate(plant, c, plant.restingState(q0), qd, options);
  EXPECT_EQ(r.stop_reason, "limit exceeded");
  EXPECT_NEAR(r.final_time, 3.0, 1e-9);  // the end of the first iteration
  EXPECT_TRUE(r.updates.empty());
  EXPECT_EQ(r.limit_exceeded.rfind("torque limit of joint", 0), 0u);
}

}  // namespace
}  // namespace ejtune
