#include <algorithm>
// Loading URDF arms (SPEC §1, §9): the seed arm written as a URDF is the planar model; fixed
// joints merge; the iiwa loads with its limits; everything else is a clear InputError.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include "model/arm_file.hpp"
#include "model/elastic_plant.hpp"
#include "model/input_error.hpp"
#include "model/urdf_chain.hpp"

namespace ejtune {
namespace {

const std::string kArms = std::string(EJTUNE_SOURCE_DIR) + "/arms/";

// A per-process scratch directory, removed at exit.
const std::filesystem::path& scratchDirectory() {
  struct Scratch {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("ejtune_urdf_test_" + std::to_string(::getpid()));
    Scratch() { std::filesystem::create_directories(path); }
    ~Scratch() { std::filesystem::remove_all(path); }
  };
  static const Scratch scratch;
  return scratch.path;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto& dir = scratchDirectory();
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// Every dynamics quantity of two models agrees at random configurations and rates.
void expectSameDynamics(const RigidBodyModel& a, const RigidBodyModel& b, unsigned seed) {
  ASSERT_EQ(a.dof(), b.dof());
  const int n = a.dof();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng);
    Eigen::VectorXd ga(n), gb(n), ca(n), cb(n);
    Eigen::MatrixXd Ga(n, n), Gb(n, n), Ma(n, n), Mb(n, n);
    a.gravity(q, ga), b.gravity(q, gb);
    a.gravityJacobian(q, Ga), b.gravityJacobian(q, Gb);
    a.massMatrix(q, Ma), b.massMatrix(q, Mb);
    a.coriolis(q, qd, ca), b.coriolis(q, qd, cb);
    EXPECT_NEAR(a.potential(q), b.potential(q), 1e-10);
    EXPECT_LT((ga - gb).norm(), 1e-10);
    EXPECT_LT((Ga - Gb).norm(), 1e-10);
    EXPECT_LT((Ma - Mb).norm(), 1e-10);
    EXPECT_LT((ca - cb).norm(), 1e-10);
  }
}

TEST(UrdfChain, SeedArmAsUrdfIsThePlanarModel) {
  const Arm planar = loadArmFile(kArms + "seed-3r.yaml");
  const Arm urdf = loadArmFile(kArms + "seed-3r-urdf.yaml");
  EXPECT_EQ(urdf.kind, ArmKind::urdf);
  EXPECT_EQ(urdf.planar(), nullptr);
  expectSameDynamics(*planar.rigid, *urdf.rigid, 1);
  EXPECT_FALSE(urdf.limits.has_value()) << "continuous joints: α over the torus, as the planar arm";
  EXPECT_EQ(urdf.drives.stiffness, planar.drives.stiffness);
}

TEST(UrdfChain, RotorMassesAreThePlanarModelsPointMassesAtTheJoints) {
  const Arm planar = loadArmFile(kArms + "seed-3r.yaml");
  const std::vector<double> rotor{2.0, 3.0, 4.0};
  const PlanarArm with_rotors(planar.links, 9.81, rotor);
  const UrdfChainInfo chain = loadUrdfChain(kArms + "seed-3r.urdf", 9.81, rotor, "test");
  expectSameDynamics(with_rotors, *chain.model, 2);

  // And through the arm file's joints.rotor_mass.
  std::ifstream in(kArms + "seed-3r-urdf.yaml");
  std::stringstream text;
  text << in.rdbuf() << "  rotor_mass: [2, 3, 4]\n";
  const Arm arm = parseArmYaml(text.str(), kArms + "seed-3r-urdf.yaml");
  expectSameDynamics(with_rotors, *arm.rigid, 3);
}

// The seed arm with link 2 cut in two halves joined by a fixed joint that also turns the frame
// (roll 90°: the second half's y is the first's z), and a heavy fixed base that must not count.
const char* kSplitSeed = R"(<?xml version="1.0"?>
<robot name="split">
  <link name="world"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="base"/></joint>
  <link name="base"><inertial><origin xyz="0 0 -0.2"/><mass value="50"/>
    <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="joint_1" type="continuous"><parent link="base"/><child link="link_1"/>
    <axis xyz="0 -1 0"/></joint>
  <link name="link_1"><inertial><origin xyz="0.5 0 0"/><mass value="10"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.8333333333333334" iyz="0" izz="0.8333333333333334"/></inertial></link>
  <joint name="joint_2" type="continuous"><parent link="link_1"/><child link="link_2a"/>
    <origin xyz="1 0 0"/><axis xyz="0 -1 0"/></joint>
  <link name="link_2a"><inertial><origin xyz="0.25 0 0"/><mass value="3.75"/>
    <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.078125" iyz="0" izz="0.078125"/></inertial></link>
  <joint name="cut" type="fixed"><parent link="link_2a"/><child link="link_2b"/>
    <origin xyz="0.5 0 0" rpy="1.5707963267948966 0 0"/></joint>
  <link name="link_2b"><inertial><origin xyz="0.25 0 0"/><mass value="3.75"/>
    <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.078125" iyz="0" izz="0.078125"/></inertial></link>
  <joint name="joint_3" type="continuous"><parent link="link_2b"/><child link="link_3"/>
    <origin xyz="0.5 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link_3"><inertial><origin xyz="0.5 0 0"/><mass value="5"/>
    <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.4166666666666667" iyz="0" izz="0.4166666666666667"/></inertial></link>
</robot>)";

TEST(UrdfChain, FixedJointsMergeIntoTheirParent) {
  // Two half rods of 3.75 kg, 0.5 m: together 7.5 kg, com at 0.5 m, 2(m l²/12 + m (l/2)²) =
  // 0.625 = 7.5·1²/12 about it, the seed's link 2.
  const Arm planar = loadArmFile(kArms + "seed-3r.yaml");
  const UrdfChainInfo chain = loadUrdfChain(writeTemp("split.urdf", kSplitSeed), 9.81, {}, "split.yaml");
  EXPECT_EQ(chain.joint_names, (std::vector<std::string>{"joint_1", "joint_2", "joint_3"}));
  expectSameDynamics(*planar.rigid, *chain.model, 4);
}

TEST(UrdfChain, IiwaLoadsWithItsJointLimits) {
  const Arm arm = loadArmFile(kArms + "iiwa7.yaml");
  ASSERT_EQ(arm.dof(), 7);
  ASSERT_TRUE(arm.limits.has_value());
  // The URDF's values, <limit lower=... upper=...>.
  const double big = 2.96705972839, small = 2.09439510239, last = 3.05432619099;
  const Eigen::VectorXd upper = (Eigen::VectorXd(7) << big, small, big, small, big, small, last).finished();
  EXPECT_LT((arm.limits->upper - upper).norm(), 1e-12);
  EXPECT_LT((arm.limits->lower + upper).norm(), 1e-12);
  const UrdfChainInfo chain = loadUrdfChain(arm.urdf_file, 9.81, {}, "iiwa7.yaml");
  EXPECT_EQ(chain.joint_names.front(), "joint_1");
  EXPECT_EQ(chain.joint_names.back(), "joint_7");
  EXPECT_TRUE(chain.has_limits);

  // At q = 0 the joint frames stack up along z; composing the URDF's rpy's by hand, each link's
  // com height is the joint height plus the com coordinate its frame maps onto world z:
  // link_1 z, link_2 y, link_3 z, link_4 y, link_5 z, link_6 y, link_7 z.
  const double height[7] = {0.1575 + 0.12, 0.36 + 0.059, 0.5645 + 0.13, 0.78 + 0.067,
                            0.9645 + 0.076, 1.18 + 0.0006, 1.261 + 0.02};
  const double mass[7] = {4, 4, 3, 2.7, 1.7, 1.8, 0.3};
  double U = 0.0;
  for (int i = 0; i < 7; ++i) U += 9.81 * mass[i] * height[i];
  EXPECT_NEAR(arm.rigid->potential(Eigen::VectorXd::Zero(7)), U, 1e-9);
}

TEST(UrdfChain, JointsLimitsInTheArmFileOverrideTheUrdf) {
  std::ifstream in(kArms + "iiwa7.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  yaml += "  limits: [[-1, 1], [-1, 1], [-1, 1], [-1, 1], [-1, 1], [-1, 1], [-0.5, 0.5]]\n";
  const Arm arm = parseArmYaml(yaml, kArms + "iiwa7.yaml");
  ASSERT_TRUE(arm.limits.has_value());
  EXPECT_EQ(arm.limits->upper[6], 0.5);
  EXPECT_EQ(arm.limits->lower[0], -1.0);
}

TEST(UrdfChain, TheCompleteModelStaysPlanarOnly) {
  const Arm arm = loadArmFile(kArms + "iiwa7.yaml");
  EXPECT_THROW(ElasticJointPlant(arm, DriveModel::complete), InputError);
  EXPECT_NO_THROW(ElasticJointPlant(arm, DriveModel::reduced));
}

std::string oneJointUrdf(const std::string& type, const std::string& extra = "") {
  return R"(<robot name="r"><link name="a"/><joint name="bad_joint" type=")" + type +
         R"("><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
         <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
         <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)" +
         extra + "</robot>";
}

// The message names the arm file, and the joint or reason.
void expectInputError(const std::string& urdf_text, const std::string& needle) {
  const std::string path = writeTemp("bad.urdf", urdf_text);
  try {
    loadUrdfChain(path, 9.81, {}, "my-arm.yaml");
    ADD_FAILURE() << "no error for " << needle;
  } catch (const InputError& e) {
    // The URDF is where the error is; the arm file that names it is in the message.
    EXPECT_EQ(e.where(), path);
    // Every error has a line, but XML that TinyXML cannot place, which says so.
    if (e.line() == 0) EXPECT_NE(std::string(e.what()).find("gives no line"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("my-arm.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// The 1-based line of the first occurrence of `needle` in `text`, counted here.
int lineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

// Issue 15: a URDF error names the line of the element at fault and the field there.
TEST(UrdfChain, ErrorsNameTheLineAndTheFieldOfTheElementAtFault) {
  struct Case {
    std::string urdf, element, field;
  };
  const std::string head = "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\"/>\n";
  const std::string joint =
      "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
      "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n";
  const std::vector<Case> cases = {
      // A negative mass: the <link> of that mass, field inertial.mass.
      {head + joint + "  <link name=\"b\">\n    <inertial><mass value=\"-2\"/>\n"
                      "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n</robot>\n",
       "<link name=\"b\">", "link[b].inertial.mass"},
      // A prismatic joint (urdfdom accepts it, the chain does not): the <joint>, field type.
      {head + "  <joint name=\"j\" type=\"prismatic\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
              "    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n  </joint>\n  <link name=\"b\"/>\n</robot>\n",
       "<joint name=\"j\"", "joint[j].type"},
      // A revolute joint without <limit>: urdfdom refuses it and names the joint in brackets.
      {head + "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
              "  </joint>\n  <link name=\"b\"/>\n</robot>\n",
       "<joint name=\"j\"", "joint[j]"},
      // A NaN in an inertia (urdfdom reads it as a finite value): that attribute, on its line.
      {head + joint + "  <link name=\"b\">\n    <inertial><mass value=\"2\"/>\n"
                      "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"NaN\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n</robot>\n",
       "<inertia ixx", "link[b].inertial.inertia.iyy"},
      {head + joint + "  <link name=\"b\">\n    <inertial><mass value=\"2\"/>\n"
                      "      <inertia ixx=\"inf\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n</robot>\n",
       "<inertia ixx", "link[b].inertial.inertia.ixx"},
      // A number out of double's range, and a negative effort limit: the attribute, on its line.
      {head + "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
              "    <origin xyz=\"0 1e400 0\"/>\n    <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n"
              "  </joint>\n  <link name=\"b\"/>\n</robot>\n",
       "<origin xyz", "joint[j].origin.xyz"},
      {head + "  <joint name=\"j\" type=\"revolute\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n"
              "    <limit lower=\"-1\" upper=\"1\" effort=\"-1\" velocity=\"1\"/>\n  </joint>\n  <link name=\"b\"/>\n</robot>\n",
       "<limit lower", "joint[j].limit.effort"},
      // Joints that do not form a tree (urdfdom's links would own each other and never be freed,
      // found by libFuzzer): the joint that closes the loop, on its line.
      {head + "  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/>\n    <child link=\"a\"/>\n  </joint>\n</robot>\n",
       "<joint name=\"j\"", "joint[j]"},
      {head + joint + "  <link name=\"b\"/>\n  <joint name=\"k\" type=\"fixed\">\n    <parent link=\"b\"/>\n"
                      "    <child link=\"a\"/>\n  </joint>\n</robot>\n",
       "<joint name=\"k\"", "joint[k]"},
      {head + joint + "  <link name=\"b\"/>\n  <link name=\"c\"/>\n  <joint name=\"k\" type=\"fixed\">\n"
                      "    <parent link=\"c\"/>\n    <child link=\"b\"/>\n  </joint>\n</robot>\n",
       "<joint name=\"k\"", "joint[k]"},
      // Malformed XML: the line TinyXML stops at.
      {head + joint + "  <link name=\"b\">\n</robot>\n", "</robot>", "xml"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    const std::string path = writeTemp("lines.urdf", c.urdf);
    try {
      loadUrdfChain(path, 9.81, {}, "lines.yaml");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path);
      EXPECT_EQ(e.field(), c.field) << e.what();
      if (c.field == "xml")  // TinyXML reports where it gave up: the end of the element left open, or later
        EXPECT_GE(e.line(), lineOf(c.urdf, "<link name=\"b\">")) << e.what();
      else
        EXPECT_EQ(e.line(), lineOf(c.urdf, c.element)) << e.what();
    }
  }
}

// The checks before urdfdom (a tree, finite numbers, the lines) read the <robot> element urdfdom
// reads, the first <robot> at the top, also when other markup comes first: urdf_fuzzer found a
// mangled prolog that made them read another element, and a self-parented link reached urdfdom
// (which leaks its links).
TEST(UrdfChain, ChecksBeforeUrdfdomReadTheRobotElementWhereverItIs) {
  struct Case {
    std::string urdf, element, field, message;
  };
  const std::string head = "<?xml version=\"1.0\"?>\n<note>before the robot</note>\n<robot name=\"r\">\n  <link name=\"a\"/>\n";
  const std::vector<Case> cases = {
      {head + "  <joint name=\"j\" type=\"fixed\">\n    <parent link=\"a\"/>\n    <child link=\"a\"/>\n  </joint>\n</robot>\n",
       "<joint name=\"j\"", "joint[j]", "both its parent and its child"},
      {head + "  <joint name=\"j\" type=\"continuous\">\n    <parent link=\"a\"/>\n    <child link=\"b\"/>\n  </joint>\n"
              "  <link name=\"b\">\n    <inertial><mass value=\"2\"/>\n"
              "      <inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"NaN\" iyz=\"0\" izz=\"1\"/></inertial>\n  </link>\n</robot>\n",
       "<inertia ixx", "link[b].inertial.inertia.iyy", "iyy"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.field);
    const std::string path = writeTemp("robot-second.urdf", c.urdf);
    try {
      loadUrdfChain(path, 9.81, {}, "robot-second.yaml");
      ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path);
      EXPECT_EQ(e.field(), c.field) << e.what();
      EXPECT_EQ(e.line(), lineOf(c.urdf, c.element)) << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  // urdf_fuzzer's input: "<?xml versilink_2\"/>..." puts a <child> element before <robot>, whose
  // joint_2 has link_2 as its parent and its child.
  const std::string path = std::string(EJTUNE_SOURCE_DIR) + "/tests/fuzz/urdf/leak-urdfdom-robot-not-first.urdf";
  std::ifstream in(path, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  ASSERT_EQ(text.compare(0, 19, "<?xml versilink_2\"/"), 0);
  try {
    loadUrdfChain(path, 9.81, {}, "fuzz.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), path);
    EXPECT_EQ(e.field(), "joint[joint_2]") << e.what();
    EXPECT_EQ(e.line(), lineOf(text, "<joint name=\"joint_2\"")) << e.what();
    EXPECT_NE(std::string(e.what()).find("the link 'link_2' is both its parent and its child"), std::string::npos)
        << e.what();
  }
}

TEST(UrdfChain, NonRevoluteJointsAreInputErrorsNamingTheJoint) {
  for (const std::string type : {"prismatic", "floating", "planar"}) {
    SCOPED_TRACE(type);
    expectInputError(oneJointUrdf(type), "bad_joint");
    expectInputError(oneJointUrdf(type), type);
  }
}

TEST(UrdfChain, BrokenChainsAreInputErrors) {
  expectInputError("<robot name='r'><link name='a'/></robot>", "no revolute");
  expectInputError("<robot name='r'><link name='a'/>", "not a valid URDF");
  expectInputError("not xml at all", "not a valid URDF");
  // Two moving branches from one link.
  expectInputError(oneJointUrdf("revolute", R"(<joint name="second" type="revolute"><parent link="a"/>
      <child link="c"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="c"/>)"),
                   "not a serial chain");
  // A mimic joint is not independent.
  expectInputError(R"(<robot name="r"><link name="a"/>
      <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="b"/>
      <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><mimic joint="j1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint><link name="c"/></robot>)",
                   "mimic");
  // An inertia that no body has.
  expectInputError(R"(<robot name="r"><link name="a"/><joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>
      <link name="b"><inertial><mass value="1"/><inertia ixx="-1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>)",
                   "positive semi-definite");
  expectInputError(oneJointUrdf("revolute").replace(oneJointUrdf("revolute").find("lower=\"-1\""), 10, "lower=\"2\" "),
                   "lower < upper");
}

TEST(UrdfChain, AMissingUrdfIsReportedByTheArmFile) {
  const std::string arm = writeTemp("lost.yaml",
                                    "kind: urdf\nurdf: nowhere.urdf\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n");
  try {
    loadArmFile(arm);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), arm);
    EXPECT_EQ(e.field(), "urdf");
  }
}

TEST(UrdfChain, TheCommandLineExitsTwoOnABadUrdf) {
  writeTemp("slide.urdf", oneJointUrdf("prismatic"));
  const std::string arm = writeTemp("slide.yaml",
                                    "kind: urdf\nurdf: slide.urdf\njoints:\n  stiffness: [1]\n  rotor_inertia: [1]\n");
  const std::string err = writeTemp("slide.err", "");
  const std::string command = std::string(EJTUNE_BINARY) + " simulate " + arm +
                              " --kp 1 --kd 1 --beta 0.3 --q0 0 --qd 0 --json > /dev/null 2> " + err;
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  std::stringstream message;
  message << in.rdbuf();
  EXPECT_NE(message.str().find("slide.yaml"), std::string::npos) << message.str();
  EXPECT_NE(message.str().find("bad_joint"), std::string::npos) << message.str();
}

// An oracle for well-formed UTF-8 independent of findBadUtf8 (model/xml_shape.hpp): decode a
// sequence's bits without checking, encode the code point again, and require the same bytes (that
// excludes stray, overlong and cut-short sequences) and no surrogate or code point past U+10FFFF.
std::string encodeUtf8(char32_t c) {
  std::string s;
  const auto put = [&](unsigned v) { s += static_cast<char>(v); };
  if (c < 0x80) put(c);
  else if (c < 0x800) put(0xC0 | c >> 6), put(0x80 | (c & 0x3F));
  else if (c < 0x10000) put(0xE0 | c >> 12), put(0x80 | (c >> 6 & 0x3F)), put(0x80 | (c & 0x3F));
  else put(0xF0 | c >> 18), put(0x80 | (c >> 12 & 0x3F)), put(0x80 | (c >> 6 & 0x3F)), put(0x80 | (c & 0x3F));
  return s;
}

// The offset of the first byte of the first ill-formed sequence in `text` (npos: none).
std::size_t firstIllFormedUtf8(const std::string& text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      ++i;
      continue;
    }
    const std::size_t length = b >= 0xF0 ? 4 : b >= 0xE0 ? 3 : 2;  // wrong guesses fail the round trip
    if (i + length > text.size()) return i;
    char32_t c = b & (0x7F >> length);
    for (std::size_t k = 1; k < length; ++k) c = c << 6 | (static_cast<unsigned char>(text[i + k]) & 0x3F);
    if (encodeUtf8(c) != text.substr(i, length) || (c >= 0xD800 && c <= 0xDFFF) || c > 0x10FFFF) return i;
    i += length;
  }
  return std::string::npos;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The line and column (1-based, in bytes) of `offset` in `text`, counted here.
std::pair<int, int> lineAndColumn(const std::string& text, std::size_t offset) {
  const auto begin = text.begin(), at = text.begin() + static_cast<std::ptrdiff_t>(offset);
  const int line = 1 + static_cast<int>(std::count(begin, at, '\n'));
  const std::size_t newline = text.rfind('\n', offset == 0 ? 0 : offset - 1);
  const std::size_t line_start = newline == std::string::npos || newline >= offset ? 0 : newline + 1;
  return {line, static_cast<int>(offset - line_start) + 1};
}

// `text` as a URDF must be refused with an InputError on the line of its first ill-formed byte.
void expectNotUtf8(const std::string& text, const std::string& path, const std::string& byte) {
  const std::size_t bad = firstIllFormedUtf8(text);
  ASSERT_NE(bad, std::string::npos) << "the test's text is well-formed";
  const auto [line, column] = lineAndColumn(text, bad);
  try {
    loadUrdfChain(path, 9.81, {}, "utf8.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where(), path);
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(e.field(), "xml") << what;
    EXPECT_NE(what.find("not UTF-8 text: byte " + byte + " at column " + std::to_string(column) + " ("),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("utf8.yaml"), std::string::npos) << what;
  }
}

// urdf_fuzzer found a heap-buffer-overflow in TinyXML 2.6.2 on this file (malformed UTF-8, and
// the text ends inside a sequence: "\xe2 "): it is refused before TinyXML reads it.
TEST(UrdfChain, TheTinyXmlUtf8CrashInputIsAnInputErrorOnTheLineOfItsFirstBadByte) {
  const std::string path = std::string(EJTUNE_SOURCE_DIR) + "/tests/fuzz/urdf/crash-tinyxml-utf8.urdf";
  const std::string text = readBytes(path);
  ASSERT_EQ(text.size(), 2441u);
  ASSERT_EQ(text.substr(text.size() - 2), "\xe2 ");
  expectNotUtf8(text, path, "0xdd");  // in type="\xddcontinuous", the first ill-formed byte
}

TEST(UrdfChain, MalformedUtf8IsAnInputErrorOnTheLineOfTheFirstBadByte) {
  const std::string seed = readBytes(kArms + "seed-3r.urdf");
  const std::size_t robot = seed.find("<robot");
  ASSERT_NE(robot, std::string::npos);
  const auto inserted = [&](const std::string& bytes) {
    return seed.substr(0, robot) + "<!-- a comment " + bytes + " -->\n" + seed.substr(robot);
  };
  struct Case {
    std::string name, text, byte;
  };
  const std::vector<Case> cases = {
      {"cut short at the end of the file", seed + "<!-- \xe2\x89", "0xe2"},
      {"0xff", inserted("\xff"), "0xff"},
      {"overlong '/'", inserted("\xc0\xaf"), "0xc0"},
      {"overlong in three bytes", inserted("\xe0\x80\xaf"), "0xe0"},
      {"a surrogate", inserted("\xed\xa0\x80"), "0xed"},
      {"past U+10FFFF", inserted("\xf4\x90\x80\x80"), "0xf4"},
      {"a stray continuation byte", inserted("\x80"), "0x80"},
      {"a lead byte before a space", inserted("\xc3 "), "0xc3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    expectNotUtf8(c.text, writeTemp("utf8.urdf", c.text), c.byte);
  }
}

TEST(UrdfChain, WellFormedMultiByteUtf8IsStillAccepted) {
  const std::string seed = readBytes(kArms + "seed-3r.urdf");
  const std::size_t robot = seed.find("<robot");
  ASSERT_NE(robot, std::string::npos);
  // ≤ ° é, the largest code points of 2, 3 and 4 bytes, and the byte-order mark.
  const std::string text = "\xef\xbb\xbf" + seed.substr(0, robot) +
                           "<!-- q \xe2\x89\xa4 90\xc2\xb0, caf\xc3\xa9; \xdf\xbf \xef\xbf\xbd \xf4\x8f\xbf\xbf -->\n" +
                           seed.substr(robot);
  ASSERT_EQ(firstIllFormedUtf8(text), std::string::npos);
  const UrdfChainInfo chain = loadUrdfChain(writeTemp("utf8-ok.urdf", text), 9.81, {}, "utf8-ok.yaml");
  EXPECT_EQ(chain.model->dof(), 3);
}

TEST(UrdfChain, TheCommandLineExitsTwoOnAUrdfThatIsNotUtf8) {
  const std::string seed = readBytes(kArms + "seed-3r.urdf");
  writeTemp("latin1.urdf", seed + "<!-- caf\xe9 -->\n");
  const std::string arm = writeTemp("latin1.yaml",
                                    "kind: urdf\nurdf: latin1.urdf\njoints:\n  stiffness: [1, 1, 1]\n  rotor_inertia: [1, 1, 1]\n");
  const std::string err = writeTemp("latin1.err", "");
  const std::string command = std::string(EJTUNE_BINARY) + " simulate " + arm +
                              " --kp 1 --kd 1 --beta 0.3 --q0 0 --qd 0 --json > /dev/null 2> " + err;
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string message = readBytes(err);
  EXPECT_NE(message.find("latin1.urdf"), std::string::npos) << message;
  EXPECT_NE(message.find("not UTF-8 text: byte 0xe9"), std::string::npos) << message;
}

}  // namespace
}  // namespace ejtune
