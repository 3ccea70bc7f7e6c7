// URDF → SpatialChain (SPEC §1): walk from the root link, merging every link attached by fixed
// joints into the body it hangs from, and following the one revolute (or continuous) joint that
// leaves each body. Parsing is urdfdom's (urdf_document.hpp); its messages make our error text.
#include "model/urdf_chain.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/spatial_arm.hpp"
#include "model/urdf_document.hpp"

namespace ejtune {

namespace {

// A rigid transform: x_parent = rotation · x_child + translation.
struct Placement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Placement then(const Placement& inner) const {
    return {rotation * inner.rotation, rotation * inner.translation + translation};
  }
};

Placement fromPose(const UrdfPose& pose) {
  const auto& r = pose.quaternion;  // w, x, y, z
  Placement p;
  p.rotation = Eigen::Quaterniond(r[0], r[1], r[2], r[3]).normalized().toRotationMatrix();
  p.translation = Eigen::Vector3d(pose.position[0], pose.position[1], pose.position[2]);
  return p;
}

Eigen::Matrix3d pointInertia(const Eigen::Vector3d& r) {
  return r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
}

class ChainBuilder {
 public:
  ChainBuilder(std::string urdf_path, std::string arm_file)
      : urdf_path_(std::move(urdf_path)), arm_file_(std::move(arm_file)) {}

  // An error in the URDF: its file, the line of the element at fault and the field there
  // (e.g. link[base].inertial.mass); the arm file that names the URDF in the message.
  [[noreturn]] void fail(const std::string& what, int line = 0, const std::string& field = "robot") const {
    throw InputError(urdf_path_, line > 0 ? line : robot_line_, field, what + " (the URDF of " + arm_file_ + ")");
  }
  [[noreturn]] void fail(const UrdfLink& link, const std::string& field, const std::string& what) const {
    fail(what, link.line, "link[" + link.name + "]." + field);
  }
  [[noreturn]] void fail(const UrdfJoint& joint, const std::string& field, const std::string& what) const {
    fail(what, joint.line, "joint[" + joint.name + "]." + field);
  }
  void setRobotLine(int line) { robot_line_ = line; }

  // Adds a link's inertial (given in its own frame, placed by `where` in the body frame) to the
  // body that one joint moves.
  void addInertial(const UrdfLink& link, const Placement& where, SpatialJointDescription& body) {
    if (!link.inertial) return;
    const UrdfInertial& in = *link.inertial;
    if (!std::isfinite(in.mass) || in.mass < 0.0)
      fail(link, "inertial.mass", "link '" + link.name + "' has a negative or non-finite mass");
    if (in.mass == 0.0) return;
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) fail(link, "inertial.inertia", "link '" + link.name + "' has a non-finite inertia");
    const double scale = std::max(I.diagonal().cwiseAbs().maxCoeff(), 1e-300);
    if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues().minCoeff() < -1e-9 * scale)
      fail(link, "inertial.inertia", "link '" + link.name + "' has an inertia that is not positive semi-definite");
    const Placement frame = where.then(fromPose(in.origin));  // inertial frame in the body frame
    const Eigen::Vector3d com = frame.translation;
    const Eigen::Matrix3d inertia = frame.rotation * I * frame.rotation.transpose();
    // Parallel-axis merge of (m1, c1, I1) and (m2, c2, I2), both about their own centres.
    const double total = body.mass + in.mass;
    const Eigen::Vector3d merged = (body.mass * body.com + in.mass * com) / total;
    body.inertia += inertia + body.mass * pointInertia(body.com - merged) +
                    in.mass * pointInertia(com - merged);
    body.com = merged;
    body.mass = total;
  }

  UrdfChainInfo build(const UrdfDocument& model, double gravity, const std::vector<double>& rotor_mass) {
    const int root = model.root;
    if (root < 0) fail("has no root link");
    // The links by name, once: UrdfDocument::link looks through them all, once per joint.
    std::unordered_map<std::string, int> by_name;
    for (int i = 0; i < static_cast<int>(model.links.size()); ++i) by_name.emplace(model.links[i].name, i);
    const auto linkOf = [&](const std::string& name) {
      const auto at = by_name.find(name);
      return at == by_name.end() ? -1 : at->second;
    };
    std::vector<SpatialJointDescription> joints;
    std::vector<double> lower, upper;
    std::vector<bool> limited;
    std::vector<double> effort, velocity;

    // Each pass collects one rigid group (a moving link and everything fixed to it) and finds
    // the single moving joint that leaves it.
    int group_root = root;
    int body = -1;  // index of the joint that moves the current group; −1 in the fixed base
    for (;;) {
      struct Pending {
        int link;
        Placement where;
      };
      std::vector<Pending> stack{{group_root, Placement{}}};
      const UrdfJoint* next = nullptr;
      Placement next_where;
      while (!stack.empty()) {
        const Pending p = stack.back();
        stack.pop_back();
        const UrdfLink& link = model.links[p.link];
        if (body >= 0) addInertial(link, p.where, joints[body]);
        for (const int j : link.child_joints) {
          const UrdfJoint& joint = model.joints[j];
          const Placement origin = p.where.then(fromPose(joint.origin));
          const int child = linkOf(joint.child);
          if (child < 0) fail(joint, "child", "joint '" + joint.name + "' names a missing child link");
          switch (joint.type) {
            case UrdfJoint::Type::fixed:
              stack.push_back({child, origin});
              break;
            case UrdfJoint::Type::revolute:
            case UrdfJoint::Type::continuous:
              if (joint.mimic)
                fail(joint, "mimic", "joint '" + joint.name + "' mimics another joint; a serial chain of independent joints is needed");
              if (next != nullptr)
                fail(joint, "parent", "not a serial chain: joints '" + next->name + "' and '" + joint.name +
                     "' both leave link '" + link.name + "' (or links fixed to it)");
              next = &joint;
              next_where = origin;
              break;
            default:
              fail(joint, "type", "joint '" + joint.name + "' is of type " + typeName(joint.type) +
                   "; only revolute and continuous joints are supported (fixed joints are merged)");
          }
        }
      }
      if (next == nullptr) break;
      if (static_cast<int>(joints.size()) == kMaxDof)
        fail(*next, "type", "more than " + std::to_string(kMaxDof) + " revolute joints");
      SpatialJointDescription d;
      d.name = next->name;
      d.origin_rotation = next_where.rotation;
      d.origin_translation = next_where.translation;
      d.axis = Eigen::Vector3d(next->axis[0], next->axis[1], next->axis[2]);
      if (!(d.axis.norm() > 1e-12) || !d.axis.allFinite()) fail(*next, "axis", "joint '" + next->name + "' has a zero axis");
      d.axis.normalize();
      double lo = -std::numeric_limits<double>::infinity();
      double hi = std::numeric_limits<double>::infinity();
      const bool has_limit = next->type == UrdfJoint::Type::revolute;
      if (has_limit) {
        if (!next->has_limit) fail(*next, "limit", "revolute joint '" + next->name + "' has no <limit>");
        lo = next->lower;
        hi = next->upper;
        if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
          fail(*next, "limit", "revolute joint '" + next->name + "' needs finite limits with lower < upper");
      }
      joints.push_back(d);
      lower.push_back(lo);
      upper.push_back(hi);
      limited.push_back(has_limit);
      // urdfdom reads a missing effort or velocity as 0: no usable limit, like a continuous joint's.
      const double inf = std::numeric_limits<double>::infinity();
      effort.push_back(next->has_limit && next->effort > 0.0 ? next->effort : inf);
      velocity.push_back(next->has_limit && next->velocity > 0.0 ? next->velocity : inf);
      body = static_cast<int>(joints.size()) - 1;
      group_root = linkOf(next->child);
    }
    if (joints.empty()) fail("has no revolute or continuous joint");
    if (!rotor_mass.empty() && rotor_mass.size() != joints.size())
      throw InputError(arm_file_, 0, "joints.rotor_mass",
                       std::to_string(rotor_mass.size()) + " entries for the " + std::to_string(joints.size()) +
                           " joints of " + urdf_path_);

    UrdfChainInfo info;
    try {
      info.model = std::make_shared<SpatialArm>(
          SpatialChain::fromJointDescriptions(joints, gravity, rotor_mass));
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    const int n = static_cast<int>(joints.size());
    info.joints = joints;
    info.lower = Eigen::Map<const Eigen::VectorXd>(lower.data(), n);
    info.upper = Eigen::Map<const Eigen::VectorXd>(upper.data(), n);
    info.effort = Eigen::Map<const Eigen::VectorXd>(effort.data(), n);
    info.velocity = Eigen::Map<const Eigen::VectorXd>(velocity.data(), n);
    info.has_limits = true;
    for (int i = 0; i < n; ++i) {
      info.joint_names.push_back(joints[i].name);
      info.has_limits = info.has_limits && limited[i];
    }
    return info;
  }

 private:
  static std::string typeName(UrdfJoint::Type type) {
    switch (type) {
      case UrdfJoint::Type::prismatic: return "prismatic";
      case UrdfJoint::Type::floating: return "floating";
      case UrdfJoint::Type::planar: return "planar";
      default: return "unknown";
    }
  }

  std::string urdf_path_;
  std::string arm_file_;
  int robot_line_ = 0;
};

}  // namespace

UrdfChainInfo loadUrdfChain(const std::string& urdf_path, double gravity,
                            const std::vector<double>& rotor_mass, const std::string& arm_file) {
  ChainBuilder builder(urdf_path, arm_file);
  const std::string text = readInputFile(urdf_path, "urdf", "URDF file");

  // A missing plug-in is an installation problem, not bad input: its runtime_error goes up as is.
  const UrdfDocument model = parseUrdf(text);
  builder.setRobotLine(model.error_line);
  if (!model.valid)
    builder.fail("not a valid URDF" + (model.messages.empty() ? std::string() : ": " + model.messages),
                 model.error_line, model.xml_error ? "xml" : model.error_field.empty() ? "robot" : model.error_field);
  return builder.build(model, gravity, rotor_mass);
}

}  // namespace ejtune
