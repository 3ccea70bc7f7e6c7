// Plug-in loading (model/plugin.hpp): the bundled plug-ins load and answer; a missing or
// mismatched plug-in is a clear error that names what was looked for and where.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <stdexcept>

#include "model/plugin.hpp"
#include "model/urdf_document.hpp"

namespace ejtune {
namespace {

// gtest's own substring check, without linking gmock.
::testing::AssertionResult HasSubstr(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << part << "' not in:\n" << text;
}

TEST(Plugin, UrdfPluginParsesAMinimalRobot) {
  // One revolute joint between two links: the document mirrors the text.
  const UrdfDocument doc = parseUrdf(R"(<robot name="r">
      <link name="base"/>
      <link name="arm"><inertial><mass value="2.5"/><origin xyz="0.1 0 0"/>
        <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="2" effort="1" velocity="1"/></joint>
    </robot>)");
  ASSERT_TRUE(doc.valid) << doc.messages;
  ASSERT_EQ(doc.links.size(), 2u);
  ASSERT_EQ(doc.joints.size(), 1u);
  EXPECT_EQ(doc.links[doc.root].name, "base");
  const UrdfJoint& j = doc.joints[0];
  EXPECT_EQ(j.name, "j1");
  EXPECT_EQ(j.type, UrdfJoint::Type::revolute);
  EXPECT_EQ(j.child, "arm");
  EXPECT_TRUE(j.has_limit);
  EXPECT_EQ(j.lower, -1.0);
  EXPECT_EQ(j.upper, 2.0);
  EXPECT_EQ(j.axis[2], 1.0);
  const UrdfLink& arm = doc.links[doc.link("arm")];
  ASSERT_TRUE(arm.inertial.has_value());
  EXPECT_EQ(arm.inertial->mass, 2.5);
  EXPECT_EQ(arm.inertial->origin.position[0], 0.1);
  EXPECT_EQ(arm.inertial->izz, 3.0);
}

TEST(Plugin, BadUrdfIsReportedNotThrown) {
  const UrdfDocument doc = parseUrdf("<robot name='r'><link name='a'/><joint name='j' type='revolute'>");
  EXPECT_FALSE(doc.valid);
}

TEST(Plugin, MissingPluginNamesTheFileAndThePlacesLookedAt) {
  setenv("EJTUNE_TEST_PLUGIN", "/nonexistent/libejtune_nothing.so", 1);
  const PluginSpec spec{"libejtune_nothing.so", "EJTUNE_TEST_PLUGIN", "", "nothing", 1, "a test"};
  try {
    pluginEntry(spec);
    FAIL() << "loaded a plug-in that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(HasSubstr(e.what(), "libejtune_nothing.so (a test)"));
    EXPECT_TRUE(HasSubstr(e.what(), "/nonexistent/libejtune_nothing.so (missing)"));
    EXPECT_TRUE(HasSubstr(e.what(), "EJTUNE_TEST_PLUGIN"));
  }
}

TEST(Plugin, AnotherVersionIsRefused) {
  // The real urdfdom plug-in, asked for an interface version it does not have.
  parseUrdf("<robot name='r'><link name='a'/></robot>");  // loads it once at the right version
  const std::string path = (std::filesystem::path(EJTUNE_BINARY).parent_path() / "libejtune_urdfdom.so").string();
  setenv("EJTUNE_TEST_URDF_PLUGIN", path.c_str(), 1);
  const PluginSpec spec{"libejtune_urdfdom.so", "EJTUNE_TEST_URDF_PLUGIN", "", "ejtune_parse_urdf",
                        kUrdfPluginVersion + 1, "a test"};
  try {
    pluginEntry(spec);
    FAIL() << "accepted a plug-in of another version";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(HasSubstr(e.what(), "not this version's plug-in"));
  }
}

}  // namespace
}  // namespace ejtune
