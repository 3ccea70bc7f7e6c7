// The urdfdom plug-in (see model/plugin.hpp for why it is one): parses URDF text with urdfdom,
// capturing its console messages, and copies what a serial chain needs into a UrdfDocument.
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <exception>

#include "model/urdf_document.hpp"

namespace {

using ejtune::UrdfDocument;
using ejtune::UrdfJoint;
using ejtune::UrdfPose;

// Collects urdfdom's error and warning lines while it parses, instead of printing them.
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  CapturedConsole() { console_bridge::useOutputHandler(this); }
  ~CapturedConsole() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages += (messages.empty() ? "" : "; ") + text;
  }
  std::string messages;
};

UrdfPose pose(const urdf::Pose& p) {
  return {{p.position.x, p.position.y, p.position.z}, {p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z}};
}

UrdfJoint::Type type(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return UrdfJoint::Type::revolute;
    case urdf::Joint::CONTINUOUS: return UrdfJoint::Type::continuous;
    case urdf::Joint::FIXED: return UrdfJoint::Type::fixed;
    case urdf::Joint::PRISMATIC: return UrdfJoint::Type::prismatic;
    case urdf::Joint::FLOATING: return UrdfJoint::Type::floating;
    case urdf::Joint::PLANAR: return UrdfJoint::Type::planar;
    default: return UrdfJoint::Type::unknown;
  }
}

void copy(const urdf::ModelInterface& model, UrdfDocument& doc) {
  // Links first (their indices), then each link's child joints in urdfdom's order.
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  for (const auto& l : links) {
    ejtune::UrdfLink link;
    link.name = l->name;
    if (l->inertial) {
      const urdf::Inertial& in = *l->inertial;
      link.inertial = ejtune::UrdfInertial{in.mass, pose(in.origin), in.ixx, in.ixy, in.ixz, in.iyy, in.iyz, in.izz};
    }
    doc.links.push_back(std::move(link));
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    for (const auto& j : links[i]->child_joints) {
      UrdfJoint joint;
      joint.name = j->name;
      joint.type = type(j->type);
      joint.child = j->child_link_name;
      joint.origin = pose(j->parent_to_joint_origin_transform);
      joint.axis = {j->axis.x, j->axis.y, j->axis.z};
      joint.mimic = static_cast<bool>(j->mimic);
      joint.has_limit = static_cast<bool>(j->limits);
      if (j->limits) {
        joint.lower = j->limits->lower, joint.upper = j->limits->upper;
        joint.effort = j->limits->effort, joint.velocity = j->limits->velocity;
      }
      doc.links[i].child_joints.push_back(static_cast<int>(doc.joints.size()));
      doc.joints.push_back(std::move(joint));
    }
  }
  if (model.getRoot()) doc.root = doc.link(model.getRoot()->name);
}

}  // namespace

extern "C" int ejtune_parse_urdf_version() { return ejtune::kUrdfPluginVersion; }

namespace {

void parse(const std::string& text, UrdfDocument& doc) {
  CapturedConsole console;
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    console.messages += (console.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  if (model) {
    copy(*model, doc);
    doc.valid = true;
  }
  doc.messages = console.messages;
}

}  // namespace

extern "C" void ejtune_parse_urdf(const std::string& text, UrdfDocument& doc) {
  doc = {};
  try {  // no exception may leave the plug-in (model/plugin.hpp)
    parse(text, doc);
  } catch (const std::exception& e) {
    doc.valid = false;
    doc.messages += (doc.messages.empty() ? "" : "; ") + std::string(e.what());
  } catch (...) {
    doc.valid = false;
    doc.messages += (doc.messages.empty() ? "" : "; ") + std::string("urdfdom failed");
  }
}
