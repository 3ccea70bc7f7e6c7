// Arm files (SPEC §9): what a good file means, and every bad-input rule — each broken file must
// raise an InputError that names the file, the line (1-based, where the offending text is)
// and the field. The expected line and field come from the test's own text, line by line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "model/arm_file.hpp"
#include "model/input_error.hpp"

namespace ejtune {
namespace {

const char* const kPath = "somewhere/test-arm.yaml";

// A valid two-link arm; the cases below edit one line of it. Line numbers are 1-based.
const std::vector<std::string> kBase = {
    "name: test-2r",                              // 1
    "kind: planar",                               // 2
    "gravity: 9.81",                              // 3
    "links:",                                     // 4
    "  - {length: 1.0, mass: 10.0}",              // 5
    "  - {length: 0.8, mass: 7.5}",               // 6
    "joints:",                                    // 7
    "  stiffness: [100, 200]",                    // 8
    "  rotor_inertia: [1, 1]",                    // 9
};

// kBase with line `line` replaced by `text` ("" deletes it; text may hold several lines);
// line kBase.size() + 1 appends.
std::string edit(size_t line, const std::string& text) {
  std::ostringstream out;
  for (size_t i = 1; i <= kBase.size() + 1; ++i) {
    if (i == line) {
      if (!text.empty()) out << text << "\n";
    } else if (i <= kBase.size()) {
      out << kBase[i - 1] << "\n";
    }
  }
  return out.str();
}
std::string append(const std::string& text) { return edit(kBase.size() + 1, text); }

struct BadCase {
  std::string what;   // the rule broken
  std::string yaml;
  int line;           // where the offending text is
  std::string field;
};

std::vector<BadCase> badCases() {
  return {
      // Unknown keys, at each level.
      {"unknown top-level key", append("colour: red"), 10, "colour"},
      {"unknown link key", edit(6, "  - {length: 0.8, mass: 7.5, colour: red}"), 6, "links[1].colour"},
      {"unknown joints key", append("  gear_ratio: [1, 1]"), 10, "joints.gear_ratio"},
      {"repeated key", append("  stiffness: [300, 400]"), 10, "joints.stiffness"},
      {"repeated top-level key", append("gravity: 1.6"), 10, "gravity"},
      // Wrong lengths.
      {"stiffness too short", edit(8, "  stiffness: [100]"), 8, "joints.stiffness"},
      {"rotor_inertia too long", edit(9, "  rotor_inertia: [1, 1, 1]"), 9, "joints.rotor_inertia"},
      {"damping length", append("  damping: [1]"), 10, "joints.damping"},
      {"link_friction length", append("  link_friction: [1, 2, 3]"), 10, "joints.link_friction"},
      {"motor_friction length", append("  motor_friction: []"), 10, "joints.motor_friction"},
      {"reduction length", append("  reduction: [100]"), 10, "joints.reduction"},
      {"rotor_mass length", append("  rotor_mass: [1, 1, 1]"), 10, "joints.rotor_mass"},
      {"limits length", append("  limits: [[-1, 1]]"), 10, "joints.limits"},
      {"stiffness not a list", edit(8, "  stiffness: 100"), 8, "joints.stiffness"},
      {"limit not a pair", append("  limits: [[-1, 1], [0, 1, 2]]"), 10, "joints.limits[1]"},
      {"com pair of three", edit(5, "  - {length: 1.0, mass: 10.0, com: [0.5, 0, 0]}"), 5, "links[0].com"},
      // Non-positive mass, length, stiffness, rotor inertia (and reduction).
      {"zero mass", edit(5, "  - {length: 1.0, mass: 0}"), 5, "links[0].mass"},
      {"negative mass", edit(6, "  - {length: 0.8, mass: -7.5}"), 6, "links[1].mass"},
      {"zero length", edit(6, "  - {length: 0, mass: 7.5}"), 6, "links[1].length"},
      {"negative length", edit(5, "  - {length: -1.0, mass: 10.0}"), 5, "links[0].length"},
      {"zero stiffness", edit(8, "  stiffness: [100, 0]"), 8, "joints.stiffness[1]"},
      {"negative stiffness", edit(8, "  stiffness: [-100, 200]"), 8, "joints.stiffness[0]"},
      {"zero rotor inertia", edit(9, "  rotor_inertia: [0, 1]"), 9, "joints.rotor_inertia[0]"},
      {"negative rotor inertia", edit(9, "  rotor_inertia: [1, -0.5]"), 9, "joints.rotor_inertia[1]"},
      {"zero reduction", append("  reduction: [100, 0]"), 10, "joints.reduction[1]"},
      // Stiffer than any gear (model/arm.hpp kLargestStiffness), and degenerate geometry: a link so
      // short that, with no inertia of its own, joint 2 moves nothing (M(q) singular).
      {"stiffness past 1e9", edit(8, "  stiffness: [100, 1e12]"), 8, "joints.stiffness[1]"},
      {"link of 1e-300 m", edit(6, "  - {length: 1e-300, mass: 7.5}"), 6, "links[1]"},
      {"link of 5e-324 m", edit(6, "  - {length: 5e-324, mass: 7.5}"), 6, "links[1]"},
      // Negative where only ≥ 0 makes sense.
      {"negative damping", append("  damping: [0, -1]"), 10, "joints.damping[1]"},
      {"negative link friction", append("  link_friction: [-1, 0]"), 10, "joints.link_friction[0]"},
      {"negative motor friction", append("  motor_friction: [0, -2]"), 10, "joints.motor_friction[1]"},
      {"negative rotor mass", append("  rotor_mass: [-1, 0]"), 10, "joints.rotor_mass[0]"},
      {"negative inertia", edit(5, "  - {length: 1.0, mass: 10.0, inertia: -0.1}"), 5, "links[0].inertia"},
      {"negative gravity", edit(3, "gravity: -9.81"), 3, "gravity"},
      {"limits upside down", append("  limits: [[-1, 1], [2, 1]]"), 10, "joints.limits[1]"},
      // NaN and infinity (YAML spells them .nan, .inf).
      {"NaN mass", edit(5, "  - {length: 1.0, mass: .nan}"), 5, "links[0].mass"},
      {"infinite length", edit(6, "  - {length: .inf, mass: 7.5}"), 6, "links[1].length"},
      {"minus infinite stiffness", edit(8, "  stiffness: [100, -.inf]"), 8, "joints.stiffness[1]"},
      {"NaN rotor inertia", edit(9, "  rotor_inertia: [.NaN, 1]"), 9, "joints.rotor_inertia[0]"},
      {"NaN gravity", edit(3, "gravity: .nan"), 3, "gravity"},
      {"infinite com", edit(5, "  - {length: 1.0, mass: 10.0, com: [0.5, .inf]}"), 5, "links[0].com[1]"},
      {"NaN inertia", edit(6, "  - {length: 0.8, mass: 7.5, inertia: .nan}"), 6, "links[1].inertia"},
      {"infinite damping", append("  damping: [.inf, 0]"), 10, "joints.damping[0]"},
      {"NaN limit", append("  limits: [[-1, 1], [.nan, 1]]"), 10, "joints.limits[1][0]"},
      {"infinite rotor mass", append("  rotor_mass: [0, .Inf]"), 10, "joints.rotor_mass[1]"},
      // Not numbers at all.
      {"word for a mass", edit(5, "  - {length: 1.0, mass: ten}"), 5, "links[0].mass"},
      {"boolean for a length", edit(6, "  - {length: yes, mass: 7.5}"), 6, "links[1].length"},
      {"list for gravity", edit(3, "gravity: [9.81]"), 3, "gravity"},
      // Missing required fields (within a mapping: the mapping's line).
      {"missing mass", edit(5, "  - {length: 1.0}"), 5, "links[0].mass"},
      {"missing length", edit(6, "  - {mass: 7.5}"), 6, "links[1].length"},
      {"missing joints", "# an arm\nlinks:\n  - {length: 1, mass: 1}\n", 2, "joints"},  // the top mapping's line
      // Wrong shapes and kinds.
      {"link not a mapping", edit(6, "  - [0.8, 7.5]"), 6, "links[1]"},
      {"links not a list", "links: {length: 1, mass: 1}\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n", 1, "links"},
      {"no links", "links: []\njoints:\n  stiffness: []\n  rotor_inertia: []\n", 1, "links"},
      {"joints not a mapping", "links:\n  - {length: 1, mass: 1}\njoints: [1, 2]\n", 3, "joints"},
      {"unknown kind", edit(2, "kind: robot"), 2, "kind"},
      {"name not text", edit(1, "name: [a, b]"), 1, "name"},
      {"urdf key on a planar arm", append("urdf: arm.urdf"), 10, "urdf"},
      {"complex key", append("  ? [a, b]\n  : 1"), 10, "joints"},
      {"missing URDF",
       "kind: urdf\nurdf: no-such-robot.urdf\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n", 2, "urdf"},
  };
}

TEST(ArmFile, EveryBadInputRuleNamesFileLineAndField) {
  for (const BadCase& c : badCases()) {
    try {
      parseArmYaml(c.yaml, kPath);
      ADD_FAILURE() << c.what << ": accepted\n" << c.yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), kPath) << c.what;
      EXPECT_EQ(e.line(), c.line) << c.what << ": " << e.what();
      EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
      const std::string message = e.what();
      EXPECT_NE(message.find(kPath), std::string::npos) << message;
      EXPECT_NE(message.find(c.field), std::string::npos) << message;
      if (c.line > 0) {
        EXPECT_NE(message.find(":" + std::to_string(c.line) + ":"), std::string::npos) << message;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << c.what << ": not an InputError: " << e.what();
    }
  }
}

// A missing top-level section has no line of its own: the message still names file and field.
TEST(ArmFile, MissingSectionsAndRequiredJointData) {
  struct Missing {
    std::string what, yaml, field;
    std::vector<int> lines;  // acceptable: no line, or the enclosing section
  };
  const std::vector<Missing> cases = {
      {"no joints", "links:\n  - {length: 1, mass: 1}\n", "joints", {0, 1}},
      {"no links", "joints:\n  stiffness: [1]\n  rotor_inertia: [1]\n", "links", {0, 1}},
      {"no stiffness", edit(8, ""), "joints.stiffness", {7, 8}},
      {"no rotor inertia", edit(9, ""), "joints.rotor_inertia", {7, 8}},
  };
  for (const Missing& c : cases) {
    try {
      parseArmYaml(c.yaml, kPath);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), kPath) << c.what;
      EXPECT_EQ(e.field(), c.field) << c.what << ": " << e.what();
      EXPECT_TRUE(std::find(c.lines.begin(), c.lines.end(), e.line()) != c.lines.end())
          << c.what << ": line " << e.line() << ": " << e.what();
    }
  }
}

TEST(ArmFile, NotYamlOrNotAMapping) {
  const std::vector<std::pair<std::string, int>> cases = {
      {"links: [1, 2\njoints: {}\n", 0},     // unclosed flow sequence: somewhere after line 1
      {"name: a\n  kind: b: c\n", 2},       // bad indentation/mapping on line 2
      {"- 1\n- 2\n", 1},                    // a list, not a mapping
      {"just words\n", 1},
      {"", 1},                              // empty file
  };
  for (const auto& [text, line] : cases) {
    try {
      parseArmYaml(text, kPath);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), kPath);
      if (line > 0) {
        EXPECT_EQ(e.line(), line) << e.what();
      } else {
        EXPECT_GE(e.line(), 1) << e.what();
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

TEST(ArmFile, FilesThatCannotBeRead) {
  const std::string missing = "/nonexistent/dir/arm.yaml";
  try {
    loadArmFile(missing);
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), missing);
  }
  const std::string directory = std::filesystem::temp_directory_path().string();
  try {
    loadArmFile(directory);
    ADD_FAILURE() << "a directory was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), directory);
  }
}

// The relative `urdf:` path is resolved beside the arm file, not the working directory.
TEST(ArmFile, UrdfPathIsRelativeToTheArmFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("ejtune_arm_file_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "robot.urdf") << "<robot name='r'/>\n";
  try {
    parseArmYaml("kind: urdf\nurdf: robot.urdf\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n",
                 (dir / "arm.yaml").string());
  } catch (const InputError& e) {
    // The URDF is found (whatever the chain loader then says about it).
    EXPECT_EQ(std::string(e.what()).find("file not found"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

// What a good file means: the defaults of SPEC §1 and §9.
TEST(ArmFile, DefaultsOfAMinimalFile) {
  const Arm arm = parseArmYaml(edit(1, "") /* no name */, "dir/minimal-arm.yaml");
  EXPECT_EQ(arm.name, "minimal-arm");  // the file's stem
  EXPECT_EQ(arm.kind, ArmKind::planar);
  EXPECT_EQ(arm.source_file, "dir/minimal-arm.yaml");
  ASSERT_EQ(arm.dof(), 2);
  EXPECT_DOUBLE_EQ(arm.gravity, 9.81);
  const PlanarLink& l1 = arm.links[1];
  EXPECT_DOUBLE_EQ(l1.length, 0.8);
  EXPECT_DOUBLE_EQ(l1.mass, 7.5);
  EXPECT_DOUBLE_EQ(l1.com_along, 0.4);              // l/2
  EXPECT_DOUBLE_EQ(l1.com_across, 0.0);
  EXPECT_DOUBLE_EQ(l1.inertia, 7.5 * 0.64 / 12.0);  // m l²/12
  EXPECT_EQ(arm.drives.stiffness, Eigen::Vector2d(100, 200));
  EXPECT_EQ(arm.drives.rotor_inertia, Eigen::Vector2d(1, 1));
  EXPECT_EQ(arm.drives.damping, Eigen::Vector2d::Zero());
  EXPECT_EQ(arm.drives.link_friction, Eigen::Vector2d::Zero());
  EXPECT_EQ(arm.drives.motor_friction, Eigen::Vector2d::Zero());
  EXPECT_EQ(arm.drives.rotor_mass, Eigen::Vector2d::Zero());
  EXPECT_FALSE(arm.limits.has_value());
  ASSERT_NE(arm.planar(), nullptr);
}

TEST(ArmFile, EveryOptionalFieldIsRead) {
  std::string full = edit(5, "  - {length: 1.0, mass: 10.0, com: [0.3, -0.05], inertia: 0.7}");
  const std::string link2 = "  - {length: 0.8, mass: 7.5}";
  full.replace(full.find(link2), link2.size(), "  - {length: 0.8, mass: 7.5, com: 0.6}");
  full += "  damping: [1, 2]\n  link_friction: [3, 4]\n  motor_friction: [5, 6]\n"
          "  reduction: [50, 80]\n  rotor_mass: [0.5, 1.5]\n  limits: [[-1.5, 1.5], [-2, 2.5]]\n";
  const Arm arm = parseArmYaml(full, kPath);
  EXPECT_EQ(arm.name, "test-2r");
  EXPECT_DOUBLE_EQ(arm.links[0].com_along, 0.3);
  EXPECT_DOUBLE_EQ(arm.links[0].com_across, -0.05);
  EXPECT_DOUBLE_EQ(arm.links[0].inertia, 0.7);
  EXPECT_DOUBLE_EQ(arm.links[1].com_along, 0.6);  // a single number: along the link
  EXPECT_DOUBLE_EQ(arm.links[1].com_across, 0.0);
  EXPECT_EQ(arm.drives.damping, Eigen::Vector2d(1, 2));
  EXPECT_EQ(arm.drives.link_friction, Eigen::Vector2d(3, 4));
  EXPECT_EQ(arm.drives.motor_friction, Eigen::Vector2d(5, 6));
  EXPECT_EQ(arm.drives.reduction, Eigen::Vector2d(50, 80));
  EXPECT_EQ(arm.drives.rotor_mass, Eigen::Vector2d(0.5, 1.5));
  ASSERT_TRUE(arm.limits.has_value());
  EXPECT_EQ(arm.limits->lower, Eigen::Vector2d(-1.5, -2));
  EXPECT_EQ(arm.limits->upper, Eigen::Vector2d(1.5, 2.5));
  // The rotor mass at joint 2 rides at the end of link 1: it weighs in the model's gravity.
  Eigen::VectorXd g(2);
  arm.rigid->gravity(Eigen::Vector2d(0, 0), g);
  EXPECT_NEAR(g[0], 9.81 * (10.0 * 0.3 + (7.5 + 1.5) * 1.0 + 7.5 * 0.6), 1e-12);
}

TEST(ArmFile, ShippedArmsLoad) {
  const Arm seed = loadArmFile(EJTUNE_SOURCE_DIR "/arms/seed-3r.yaml");
  ASSERT_EQ(seed.dof(), 3);
  EXPECT_EQ(seed.drives.stiffness, Eigen::Vector3d(14210, 29800, 13500));
  EXPECT_DOUBLE_EQ(seed.links[1].mass, 7.5);
  const Arm two = loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-2r.yaml");
  EXPECT_EQ(two.dof(), 2);
  const Arm four = loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-4r-offaxis.yaml");
  ASSERT_EQ(four.dof(), 4);
  EXPECT_NE(four.links[0].com_across, 0.0);
  EXPECT_GT(four.drives.damping.minCoeff(), 0.0);
  EXPECT_GT(four.drives.link_friction.minCoeff(), 0.0);
  EXPECT_GT(four.drives.rotor_mass.minCoeff(), 0.0);
}

TEST(ArmFile, TooManyLinks) {
  std::string text = "links:\n";
  for (int i = 0; i < kMaxDof + 1; ++i) text += "  - {length: 0.1, mass: 1}\n";
  text += "joints:\n  stiffness: 1\n  rotor_inertia: 1\n";
  try {
    parseArmYaml(text, kPath);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "links");
    EXPECT_EQ(e.line(), 2);
  }
}

}  // namespace
}  // namespace ejtune

namespace ejtune {
namespace {

// Degenerate geometry at load (model/mass_matrix_check.hpp). For two planar links the tip pivot is
// M₂₂ = m₂ (l₂²/12 + a₂²) (uniform link 2, centre of mass a₂ from its joint): with l₂ = 1,
// a₂ = 0.5 it is m₂/3, against M₁₁ ≥ 10/3 + 1/4 from link 1 — a ratio below 64 ε at m₂ = 1e-14
// (rejected) and 1e3 times above it at m₂ = 1e-11 (a light link, accepted: stiff, not singular).
TEST(ArmFile, APivotBelowWorkingPrecisionIsRefusedAndALightLinkIsNot) {
  auto withSecondMass = [](const std::string& mass) { return edit(6, "  - {length: 1.0, mass: " + mass + "}"); };
  EXPECT_NO_THROW(parseArmYaml(withSecondMass("1e-11"), kPath));
  try {
    parseArmYaml(withSecondMass("1e-14"), kPath);
    ADD_FAILURE() << "a link of 1e-14 kg accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.field(), "links[1]");
    EXPECT_NE(std::string(e.what()).find("link 2 is degenerate"), std::string::npos) << e.what();
  }
  // A link of no length that has an inertia of its own about its joint is a flywheel: fine.
  EXPECT_NO_THROW(parseArmYaml(edit(6, "  - {length: 1e-300, mass: 7.5, inertia: 0.1}"), kPath));
}

// A URDF whose only link is a point mass on its joint axis: nothing for the joint to move.
TEST(ArmFile, AUrdfLinkWithNoInertiaAboutItsAxisIsRefusedNamingTheJoint) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("ejtune-degenerate-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "point.urdf") << R"(<robot name="point">
  <link name="base"/>
  <link name="tip"><inertial><origin xyz="0 0 0"/><mass value="1"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="spin" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>
)";
  std::ofstream(dir / "arm.yaml") << "kind: urdf\nurdf: point.urdf\njoints:\n  stiffness: [100]\n  rotor_inertia: [1]\n";
  try {
    loadArmFile((dir / "arm.yaml").string());
    ADD_FAILURE() << "a link with no inertia about its axis accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "urdf");
    EXPECT_NE(std::string(e.what()).find("joint 'spin'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ejtune
