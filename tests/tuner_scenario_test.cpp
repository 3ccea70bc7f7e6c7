// Scenario sets for tune and verify (SPEC §5, §8): the YAML file format and its errors, random
// draws over the joint domain, the default set and how --q0/--qd join a set.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <unistd.h>

#include "model/arm_file.hpp"
#include "model/input_error.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune {
namespace {

const Arm& seedArm() {
  static const Arm arm = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  return arm;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("tuner_scenario_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ScenarioFile, ReadsListsWithPiExpressions) {
  const std::string path = writeTemp("good.yaml",
                                     "- {q0: [-pi/2, 0, 0], qd: [pi/4, 0, pi/2]}\n"
                                     "- q0: [0.1, 0.2, 0.3]\n"
                                     "  qd: [1, -1, 2*pi/3]\n");
  const auto set = readScenarioFile(path, 3);
  ASSERT_EQ(set.size(), 2u);
  EXPECT_DOUBLE_EQ(set[0].q0[0], -M_PI / 2);
  EXPECT_DOUBLE_EQ(set[0].qd[2], M_PI / 2);
  EXPECT_DOUBLE_EQ(set[1].qd[2], 2 * M_PI / 3);
  EXPECT_EQ(set[1].origin, "file:2");
}

TEST(ScenarioFile, RoundTripsThroughWrite) {
  const auto original = randomScenarios(seedArm(), 3, 7);
  const std::string path = writeTemp("roundtrip.yaml", "");
  writeScenarioFile(path, original);
  const auto back = readScenarioFile(path, 3);
  ASSERT_EQ(back.size(), original.size());
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_EQ(back[k].q0, original[k].q0);  // 17 digits: exact
    EXPECT_EQ(back[k].qd, original[k].qd);
  }
}

// Every broken file names the file, the line and the field.
TEST(ScenarioFile, ErrorsNameFileLineAndField) {
  struct Case {
    const char* text;
    int line;
    const char* field;
  };
  const Case cases[] = {
      {"- {q0: [0, 0, 0], qd: [0, 0]}\n", 1, "[0].qd"},
      {"- {q0: [0, 0, 0], qd: [0, 0, 0]}\n- {q0: [0, 0, 0], qd: [0, x, 0]}\n", 2, "[1].qd[1]"},
      {"- {q0: [0, 0, 0]}\n", 1, "[0].qd"},
      {"- {q0: [0, 0, 0], qd: [0, 0, 0], speed: 3}\n", 1, "[0].speed"},
      {"- {q0: [0, 0, 0], qd: [0, 0, 0]}\n- 5\n", 2, "[1]"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = writeTemp("bad" + std::to_string(k++) + ".yaml", c.text);
    try {
      readScenarioFile(path, 3);
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path);
      EXPECT_EQ(e.line(), c.line) << c.text;
      EXPECT_EQ(e.field(), c.field) << c.text;
    }
  }
  EXPECT_THROW(readScenarioFile(writeTemp("empty.yaml", "[]\n"), 3), InputError);
  EXPECT_THROW(readScenarioFile("/nonexistent/scenarios.yaml", 3), InputError);
}

TEST(RandomScenarios, ReproducibleAndInsideTheTorus) {
  const auto a = randomScenarios(seedArm(), 50, 3), b = randomScenarios(seedArm(), 50, 3);
  const auto c = randomScenarios(seedArm(), 50, 4);
  ASSERT_EQ(a.size(), 50u);
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].q0, b[k].q0);
    EXPECT_EQ(a[k].qd, b[k].qd);
    differs = differs || a[k].qd != c[k].qd;
    EXPECT_TRUE((a[k].q0.array() >= -M_PI).all() && (a[k].q0.array() < M_PI).all());
    EXPECT_TRUE((a[k].qd.array() >= -M_PI).all() && (a[k].qd.array() < M_PI).all());
  }
  EXPECT_TRUE(differs) << "another seed must give other scenarios";
  // Uniform over [−π, π): the mean of 300 draws is within 4 standard errors (π/√3/√300) of 0.
  double sum = 0.0;
  for (const auto& s : a) sum += s.q0.sum() + s.qd.sum();
  EXPECT_LT(std::abs(sum / 300.0), 4.0 * M_PI / std::sqrt(3.0) / std::sqrt(300.0));
}

TEST(RandomScenarios, StayInsideJointLimits) {
  Arm arm = seedArm();
  arm.limits = JointLimits{Eigen::Vector3d(-0.5, 0.0, 1.0), Eigen::Vector3d(0.5, 0.2, 1.5)};
  for (const auto& s : randomScenarios(arm, 40, 9)) {
    EXPECT_TRUE((s.q0.array() >= arm.limits->lower.array()).all() && (s.q0.array() <= arm.limits->upper.array()).all());
    EXPECT_TRUE((s.qd.array() >= arm.limits->lower.array()).all() && (s.qd.array() <= arm.limits->upper.array()).all());
  }
}

TEST(ResolveScenarios, DefaultIsTheSeedScenarioForThreeJoints) {
  const auto set = resolveScenarios({}, seedArm());
  ASSERT_EQ(set.size(), 1u);
  EXPECT_TRUE(set[0].q0.isApprox(Eigen::Vector3d(-M_PI / 2, 0, 0)));
  EXPECT_TRUE(set[0].qd.isApprox(Eigen::Vector3d(M_PI / 4, 0, M_PI / 2)));
}

TEST(ResolveScenarios, DefaultIsFourRandomForOtherArms) {
  const Arm two = loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-2r.yaml");
  ScenarioRequest request;
  request.seed = 5;
  const auto set = resolveScenarios(request, two);
  ASSERT_EQ(set.size(), static_cast<std::size_t>(kDefaultRandomScenarios));
  EXPECT_EQ(set[0].q0, randomScenarios(two, 1, 5)[0].q0);
}

TEST(ResolveScenarios, GivenPairComesFirstAndFlagsAreChecked) {
  ScenarioRequest request;
  request.random = 3;
  request.seed = 2;
  request.q0 = Eigen::Vector3d(0.1, 0.2, 0.3);
  request.qd = Eigen::Vector3d(0.4, 0.5, 0.6);
  const auto set = resolveScenarios(request, seedArm());
  ASSERT_EQ(set.size(), 4u);
  EXPECT_EQ(set[0].origin, "given");
  EXPECT_EQ(set[1].qd, randomScenarios(seedArm(), 3, 2)[0].qd);

  ScenarioRequest half;
  half.q0 = Eigen::Vector3d::Zero();
  EXPECT_THROW(resolveScenarios(half, seedArm()), InputError);
  ScenarioRequest both;
  both.file = "x.yaml";
  both.random = 2;
  EXPECT_THROW(resolveScenarios(both, seedArm()), InputError);
}

TEST(HeldOut, DrawnWithAnotherSeed) {
  const auto tuning = randomScenarios(seedArm(), 4, 11);
  const auto held = heldOutScenarios(seedArm(), 4, 11);
  ASSERT_EQ(held.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NE(held[k].qd, tuning[k].qd);
  EXPECT_EQ(held[0].qd, randomScenarios(seedArm(), 1, 12)[0].qd);
}

}  // namespace
}  // namespace ejtune
