// A URDF file as urdfdom reads it, in plain types: what the urdfdom plug-in
// (model/urdfdom/urdf_plugin.cpp) hands to the chain builder (urdf_chain.cpp). Only the parts a
// serial chain needs: links with their inertials, joints with type, origin, axis and limits.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ejtune {

struct UrdfPose {
  std::array<double, 3> position{0.0, 0.0, 0.0};
  std::array<double, 4> quaternion{1.0, 0.0, 0.0, 0.0};  ///< w, x, y, z
};

struct UrdfInertial {
  double mass = 0.0;
  UrdfPose origin;
  double ixx = 0, ixy = 0, ixz = 0, iyy = 0, iyz = 0, izz = 0;
};

struct UrdfJoint {
  enum class Type { revolute, continuous, fixed, prismatic, floating, planar, unknown };
  std::string name;
  Type type = Type::unknown;
  std::string child;  ///< the child link's name
  UrdfPose origin;    ///< parent link frame → joint frame
  std::array<double, 3> axis{1.0, 0.0, 0.0};
  bool mimic = false;
  bool has_limit = false;  ///< a <limit> element
  double lower = 0.0, upper = 0.0;
  double effort = 0.0, velocity = 0.0;  ///< <limit effort velocity>; 0 where not given
  int line = 0;  ///< the line of its <joint> element (0: not known)
};

struct UrdfLink {
  std::string name;
  std::optional<UrdfInertial> inertial;
  std::vector<int> child_joints;  ///< indices into UrdfDocument::joints, in urdfdom's order
  int line = 0;  ///< the line of its <link> element (0: not known)
};

struct UrdfDocument {
  bool valid = false;        ///< urdfdom parsed it
  std::string messages;      ///< urdfdom's errors and warnings, "; "-separated
  int error_line = 0;        ///< where the XML is malformed, or the <robot> line (0: not known)
  std::string error_field;   ///< the element urdfdom's message names, e.g. "joint[j1]" (else empty)
  bool xml_error = false;    ///< not even XML, or XML beyond the limits below (error_line says where)
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
  int root = -1;             ///< index into links

  /// The link named `name`, or −1.
  int link(const std::string& name) const {
    for (int i = 0; i < static_cast<int>(links.size()); ++i)
      if (links[i].name == name) return i;
    return -1;
  }
};

/// Parses URDF text with urdfdom (through its plug-in; see model/plugin.hpp). Never throws for
/// bad URDF: `valid` is false and `messages` says why. Throws std::runtime_error if the plug-in
/// cannot be loaded.
/// XML deeper than kUrdfMaxDepth, with more than kUrdfMaxElements elements or with an element of
/// more than kUrdfMaxAttributes attributes is refused (not valid, with the line) before urdfdom
/// parses it: the time to read a URDF is then linear in its size.
UrdfDocument parseUrdf(const std::string& text);
inline constexpr int kUrdfMaxDepth = 64;
inline constexpr long kUrdfMaxElements = 100000;
inline constexpr long kUrdfMaxAttributes = 256;

inline constexpr int kUrdfPluginVersion = 3;  // 2: joint effort and velocity; 3: lines
using UrdfPluginParse = void (*)(const std::string&, UrdfDocument&);

}  // namespace ejtune
