// The urdfdom plug-in (see model/plugin.hpp for why it is one): parses URDF text with urdfdom,
// capturing its console messages, and copies what a serial chain needs into a UrdfDocument.
#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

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

// The lines of the <link> and <joint> elements by name, and where <robot> starts: urdfdom keeps
// none, so its messages and the chain builder's cannot say where. TinyXML is the reader urdfdom
// itself uses (a first, separate pass: malformed XML is reported here, with its line).
struct XmlLines {
  int robot = 0;
  std::map<std::string, int> links, joints;
};

// The numeric attributes a chain is built from, by element: each must be finite numbers in full
// ("NaN", "1e400", "1x" are refused here: urdfdom's own reading lets some through as finite
// values), and a joint's effort and velocity limits must not be negative (0 is urdfdom's "none").
struct NumericAttribute {
  const char* element;
  const char* attribute;
  bool non_negative;
};
constexpr NumericAttribute kNumeric[] = {
    // A negative mass is not refused here: the chain builder says so, on the <link>.
    {"mass", "value", false},    {"inertia", "ixx", false},     {"inertia", "ixy", false},
    {"inertia", "ixz", false},   {"inertia", "iyy", false},     {"inertia", "iyz", false},
    {"inertia", "izz", false},   {"origin", "xyz", false},      {"origin", "rpy", false},
    {"axis", "xyz", false},      {"limit", "lower", false},     {"limit", "upper", false},
    {"limit", "effort", true},   {"limit", "velocity", true},   {"dynamics", "damping", false},
    {"dynamics", "friction", false}};

// Where an element sits, for the message: link[l1].inertial.inertia, joint[j1].limit.
std::string fieldOf(const TiXmlElement& top, const std::string& path, const char* attribute) {
  const char* name = top.Attribute("name");
  return top.ValueStr() + "[" + (name ? name : "?") + "]" + path + "." + attribute;
}

// The first bad numeric attribute under `e` (recursion bounded: the XML's depth is checked first).
bool checkNumbers(const TiXmlElement& top, const TiXmlElement& e, const std::string& path, UrdfDocument& doc) {
  for (const NumericAttribute& n : kNumeric) {
    if (e.ValueStr() != n.element) continue;
    const char* value = e.Attribute(n.attribute);
    if (!value) continue;
    std::istringstream tokens(value);
    for (std::string token; tokens >> token;) {
      errno = 0;
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      const bool number = end && *end == '\0' && errno != ERANGE && std::isfinite(v);
      if (number && !(n.non_negative && v < 0.0)) continue;
      doc.error_line = e.Row();
      doc.error_field = fieldOf(top, path, n.attribute);
      doc.messages = std::string(n.element) + " " + n.attribute + "='" + std::string(value).substr(0, 40) + "': " +
                     (number ? "must not be negative" : "'" + token.substr(0, 40) + "' is not a finite number");
      return false;
    }
  }
  for (const TiXmlElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement())
    if (!checkNumbers(top, *c, path + "." + c->ValueStr(), doc)) return false;
  return true;
}

// The joints' parent → child links must form a tree before urdfdom sees them: a joint whose
// child is its own parent, or a loop of joints, makes urdfdom's links own each other (shared
// pointers in a cycle, never freed: libFuzzer found it) and is no chain anyway.
struct JointEdge {
  std::string joint, parent;
  int line = 0;
};

bool checkTree(const TiXmlElement& robot, UrdfDocument& doc) {
  std::map<std::string, JointEdge> parent_of;  // child link → the joint that carries it
  auto fail = [&](const JointEdge& edge, const std::string& what) {
    doc.error_line = edge.line;
    doc.error_field = "joint[" + edge.joint + "]";
    doc.messages = what;
    return false;
  };
  for (const TiXmlElement* e = robot.FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const TiXmlElement* parent = e->FirstChildElement("parent");
    const TiXmlElement* child = e->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    if (!p || !c) continue;  // urdfdom says what is missing
    const JointEdge edge{e->Attribute("name") ? e->Attribute("name") : "?", p, e->Row()};
    if (edge.parent == c) return fail(edge, std::string("the link '") + c + "' is both its parent and its child");
    if (const auto [at, fresh] = parent_of.emplace(c, edge); !fresh)
      return fail(edge, std::string("the link '") + c + "' is already the child of joint '" + at->second.joint +
                            "': a link has one parent");
  }
  // One parent each: walking up from any link ends at a root or comes back (a loop). Each link is
  // walked once (linear in the joints: a URDF may have many).
  std::map<std::string, int> state;  // 1: on the walk now, 2: known to reach a root
  for (const auto& entry : parent_of) {
    std::vector<std::string> walk;
    for (std::string link = entry.first;;) {
      int& s = state[link];
      if (s == 2) break;
      if (s == 1) {  // a loop through `link`: blame its joint that comes last in the file
        const JointEdge* last = &parent_of.at(link);
        for (std::string l = last->parent; l != link; l = parent_of.at(l).parent)
          if (parent_of.at(l).line > last->line) last = &parent_of.at(l);
        return fail(*last, "its links form a loop through the link '" + link + "': a chain is a tree");
      }
      s = 1;
      walk.push_back(link);
      const auto up = parent_of.find(link);
      if (up == parent_of.end()) break;
      link = up->second.parent;
    }
    for (const auto& link : walk) state[link] = 2;
  }
  return true;
}

bool readLines(const std::string& text, UrdfDocument& doc, XmlLines& lines) {
  TiXmlDocument xml;
  xml.Parse(text.c_str());
  if (xml.Error()) {
    doc.error_line = xml.ErrorRow() > 0 ? xml.ErrorRow() : 0;
    doc.xml_error = true;
    doc.messages = std::string("malformed XML: ") + xml.ErrorDesc() +
                   (doc.error_line > 0 ? "" : " (TinyXML gives no line for this one)");
    return false;
  }
  // The element urdfdom builds the model from: the first <robot> at the top (FirstChildElement),
  // not the document's first element (RootElement). They differ when a mangled prolog or other
  // markup comes before <robot>; then the tree check ran on the wrong element and a self-parented
  // link reached urdfdom, which leaks its links (urdf_fuzzer).
  const TiXmlElement* robot = xml.FirstChildElement("robot");
  if (!robot) return true;  // urdfdom says so
  lines.robot = robot->Row();
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (e->ValueStr() == "link") lines.links.emplace(name, e->Row());
    if (e->ValueStr() == "joint") lines.joints.emplace(name, e->Row());
    if ((e->ValueStr() == "link" || e->ValueStr() == "joint") && !checkNumbers(*e, *e, "", doc)) return false;
  }
  return checkTree(*robot, doc);
}

// urdfdom names what it rejects in brackets ("Joint [j1] is of type PRISMATIC without limits",
// "child link [x] of joint [j2] not found"): the first bracketed name that is a joint or a link
// of the file gives the line and the field.
void blame(UrdfDocument& doc, const XmlLines& lines) {
  for (std::size_t open = doc.messages.find('['); open != std::string::npos; open = doc.messages.find('[', open + 1)) {
    const std::size_t close = doc.messages.find(']', open);
    if (close == std::string::npos) return;
    const std::string name = doc.messages.substr(open + 1, close - open - 1);
    const bool joint = doc.messages.compare(open >= 6 ? open - 6 : 0, 6, "joint ") == 0 ||
                       doc.messages.compare(open >= 6 ? open - 6 : 0, 6, "Joint ") == 0;
    const std::map<std::string, int>* order[2] = {&lines.links, &lines.joints};
    if (joint) std::swap(order[0], order[1]);
    for (const auto* map : order)
      if (auto at = map->find(name); at != map->end()) {
        doc.error_line = at->second;
        doc.error_field = std::string(map == &lines.joints ? "joint[" : "link[") + name + "]";
        return;
      }
  }
}

void parse(const std::string& text, UrdfDocument& doc) {
  XmlLines lines;
  if (!readLines(text, doc, lines)) return;
  doc.error_line = lines.robot;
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
    for (auto& link : doc.links)
      if (auto at = lines.links.find(link.name); at != lines.links.end()) link.line = at->second;
    for (auto& joint : doc.joints)
      if (auto at = lines.joints.find(joint.name); at != lines.joints.end()) joint.line = at->second;
  }
  doc.messages = console.messages;
  if (!doc.valid) blame(doc, lines);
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
