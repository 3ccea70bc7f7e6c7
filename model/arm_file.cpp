#include "model/arm_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/mass_matrix_check.hpp"
#include "model/text_format.hpp"
#include "model/sampling_rules.hpp"
#include "model/urdf_chain.hpp"
#include "model/yaml_document.hpp"
#include "model/yaml_reader.hpp"

namespace ejtune {

namespace {

using Reader = YamlFieldReader;

PlanarLink readLink(const Reader& r, const YAML::Node& node, int index) {
  const std::string prefix = "links[" + std::to_string(index) + "].";
  r.requireMap(node, "links[" + std::to_string(index) + "]");
  r.rejectUnknownKeys(node, prefix, {"length", "mass", "com", "inertia"});
  if (!node["length"]) r.fail(node, prefix + "length", "is required");
  if (!node["mass"]) r.fail(node, prefix + "mass", "is required");
  PlanarLink link;
  link.length = r.positive(node["length"], prefix + "length");
  link.mass = r.positive(node["mass"], prefix + "mass");
  link.com_along = link.length / 2.0;
  link.com_across = 0.0;
  if (const YAML::Node com = node["com"]) {
    if (com.IsSequence()) {
      if (com.size() != 2) r.fail(com, prefix + "com", "must be a number or a pair [along, across]");
      link.com_along = r.number(com[0], prefix + "com[0]");
      link.com_across = r.number(com[1], prefix + "com[1]");
    } else {
      link.com_along = r.number(com, prefix + "com");
    }
  }
  link.inertia = link.mass * link.length * link.length / 12.0;
  if (const YAML::Node inertia = node["inertia"]) {
    link.inertia = r.number(inertia, prefix + "inertia");
    if (link.inertia < 0.0) r.fail(inertia, prefix + "inertia", "must be non-negative");
  }
  return link;
}

// Why a link found by degenerateLink() cannot be simulated.
std::string degenerateText(const DegenerateLink& bad) {
  const std::string j = std::to_string(bad.joint + 1);
  return "is degenerate: with the links beyond it free, joint " + j + " moves an inertia of " +
         formatNumber(bad.pivot, 3) + " kg m² against the mass matrix's largest entry " + formatNumber(bad.scale, 3) +
         " kg m² (q = " + vectorText(bad.q) + "): M(q) is singular to working precision, and no acceleration "
         "can be computed. A link needs a length, or an inertia about its joint axis, that is not negligible";
}

// Degenerate geometry (model/mass_matrix_check.hpp), named where the file gives it: a planar
// arm's links[i] at its line, a URDF arm's joint at the arm file's urdf: line.
void rejectDegenerateGeometry(const Reader& r, const YAML::Node& root, const Arm& arm) {
  const auto bad = degenerateLink(*arm.rigid, arm.limits ? &*arm.limits : nullptr);
  if (!bad) return;
  if (arm.kind == ArmKind::planar)
    r.fail(root["links"][bad->joint], "links[" + std::to_string(bad->joint) + "]",
           "link " + std::to_string(bad->joint + 1) + " " + degenerateText(*bad));
  r.fail(root["urdf"], "urdf",
         "the link moved by joint '" + arm.urdf_joints[bad->joint].name + "' of " + arm.urdf_file + " " +
             degenerateText(*bad));
}

void readJoints(const Reader& r, const YAML::Node& joints, int n, Arm& arm) {
  r.requireMap(joints, "joints");
  r.rejectUnknownKeys(joints, "joints.",
                      {"stiffness", "rotor_inertia", "damping", "link_friction", "motor_friction",
                       "limits", "reduction", "rotor_mass", "torque_limit", "speed_limit",
                       "spring_torque_limit"});
  using Sign = Reader::Sign;
  JointDrives d = defaultDrives(n);
  if (!joints["stiffness"]) r.fail(joints, "joints.stiffness", "is required");
  if (!joints["rotor_inertia"]) r.fail(joints, "joints.rotor_inertia", "is required");
  d.stiffness = r.vector(joints["stiffness"], "joints.stiffness", n, Sign::positive);
  for (int i = 0; i < n; ++i)
    if (d.stiffness[i] > kLargestStiffness)
      r.fail(joints["stiffness"][i], "joints.stiffness[" + std::to_string(i) + "]", kTooStiff);
  d.rotor_inertia = r.vector(joints["rotor_inertia"], "joints.rotor_inertia", n, Sign::positive);
  if (joints["damping"]) d.damping = r.vector(joints["damping"], "joints.damping", n, Sign::nonnegative);
  if (joints["link_friction"])
    d.link_friction = r.vector(joints["link_friction"], "joints.link_friction", n, Sign::nonnegative);
  if (joints["motor_friction"])
    d.motor_friction =
        r.vector(joints["motor_friction"], "joints.motor_friction", n, Sign::nonnegative);
  if (joints["reduction"]) d.reduction = r.vector(joints["reduction"], "joints.reduction", n, Sign::positive);
  if (joints["rotor_mass"])
    d.rotor_mass = r.vector(joints["rotor_mass"], "joints.rotor_mass", n, Sign::nonnegative);
  arm.drives = d;
  // Actuator limits (SPEC §2, §9): for a URDF arm these override the URDF's <limit effort velocity>.
  ActuatorLimits& limits = arm.actuator_limits;
  if (joints["torque_limit"]) limits.torque = r.vector(joints["torque_limit"], "joints.torque_limit", n, Sign::positive);
  if (joints["speed_limit"]) limits.speed = r.vector(joints["speed_limit"], "joints.speed_limit", n, Sign::positive);
  if (joints["spring_torque_limit"])
    limits.spring_torque = r.vector(joints["spring_torque_limit"], "joints.spring_torque_limit", n, Sign::positive);

  if (const YAML::Node limits = joints["limits"]) {
    if (!limits.IsSequence() || static_cast<int>(limits.size()) != n)
      r.fail(limits, "joints.limits", "must be a list of " + std::to_string(n) + " pairs [lower, upper]");
    JointLimits box{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) {
      const std::string f = "joints.limits[" + std::to_string(i) + "]";
      if (!limits[i].IsSequence() || limits[i].size() != 2) r.fail(limits[i], f, "must be a pair [lower, upper]");
      box.lower[i] = r.number(limits[i][0], f + "[0]");
      box.upper[i] = r.number(limits[i][1], f + "[1]");
      if (!(box.lower[i] < box.upper[i])) r.fail(limits[i], f, "lower must be below upper");
    }
    arm.limits = box;
  }
}

}  // namespace

Arm parseArmYaml(const std::string& text, const std::string& path) {
  const Reader r(path);
  const YAML::Node root = loadYamlDocument(text, path, "arm file");
  if (!root.IsMap()) throw InputError(path, 1, "", "an arm file must be a YAML mapping (SPEC §9)");
  r.rejectUnknownKeys(root, "", {"name", "kind", "urdf", "gravity", "links", "joints", "controller", "uncertainty"});

  Arm arm;
  arm.source_file = path;
  arm.name = root["name"] ? r.text(root["name"], "name")
                          : std::filesystem::path(path).stem().string();
  const std::string kind = root["kind"] ? r.text(root["kind"], "kind") : "planar";
  if (kind != "planar" && kind != "urdf")
    r.fail(root["kind"], "kind", "must be 'planar' or 'urdf', not '" + kind + "'");
  arm.kind = kind == "planar" ? ArmKind::planar : ArmKind::urdf;
  arm.gravity = root["gravity"] ? r.number(root["gravity"], "gravity") : 9.81;
  if (arm.gravity < 0.0) r.fail(root["gravity"], "gravity", "must be non-negative (g0 along −y or −z)");
  if (!root["joints"]) throw InputError(path, root.Mark().line + 1, "joints", "is required (missing from the mapping that starts here)");

  if (arm.kind == ArmKind::planar) {
    if (root["urdf"]) r.fail(root["urdf"], "urdf", "only for kind: urdf");
    const YAML::Node links = root["links"];
    if (!links) throw InputError(path, root.Mark().line + 1, "links", "is required for a planar arm (missing from the mapping that starts here)");
    if (!links.IsSequence() || links.size() == 0)
      r.fail(links, "links", "must be a non-empty list of links");
    if (links.size() > static_cast<size_t>(kMaxDof))
      r.fail(links, "links", "at most " + std::to_string(kMaxDof) + " links are supported");
    for (size_t i = 0; i < links.size(); ++i) arm.links.push_back(readLink(r, links[i], static_cast<int>(i)));
    const int n = static_cast<int>(arm.links.size());
    readJoints(r, root["joints"], n, arm);
    rebuildPlanarModel(arm);
  } else {
    if (root["links"]) r.fail(root["links"], "links", "a urdf arm takes its links from the URDF");
    if (!root["urdf"]) throw InputError(path, root.Mark().line + 1, "urdf", "is required for kind: urdf (missing from the mapping that starts here)");
    const std::string rel = r.text(root["urdf"], "urdf");
    std::filesystem::path urdf = rel;
    if (urdf.is_relative()) urdf = std::filesystem::path(path).parent_path() / urdf;
    std::error_code ec;  // a symlink loop is an error code here, not a filesystem_error
    if (!std::filesystem::is_regular_file(urdf, ec))
      r.fail(root["urdf"], "urdf",
             (ec && ec.value() != ENOENT ? ec.message() + ": "
              : std::filesystem::exists(urdf, ec) ? "not a regular file (a directory or a device): "
                                                  : "file not found: ") +
                 urdf.string());
    arm.urdf_file = urdf.string();
    // The chain's joint count fixes N; rotor masses are read after we know it.
    UrdfChainInfo chain = loadUrdfChain(arm.urdf_file, arm.gravity, {}, path);
    const int n = chain.model->dof();
    readJoints(r, root["joints"], n, arm);
    if (arm.drives.rotor_mass.any()) {
      const auto& m = arm.drives.rotor_mass;
      chain = loadUrdfChain(arm.urdf_file, arm.gravity, std::vector<double>(m.data(), m.data() + n), path);
    }
    arm.rigid = chain.model;
    // The URDF's <limit effort velocity> where the arm file gives none; a joint without one is
    // unlimited (+inf), a chain without any has no such limit.
    if (!arm.actuator_limits.torque.size() && chain.effort.array().isFinite().any())
      arm.actuator_limits.torque = chain.effort;
    if (!arm.actuator_limits.speed.size() && chain.velocity.array().isFinite().any())
      arm.actuator_limits.speed = chain.velocity;
    arm.urdf_joints = chain.joints;
    // The URDF's limits are the α domain; a continuous joint among limited ones spans a full
    // turn, [−π, π] (the torus in that coordinate).
    if (!arm.limits && chain.lower.array().isFinite().any()) {
      JointLimits box{chain.lower, chain.upper};
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(box.lower[i])) box.lower[i] = -M_PI;
        if (!std::isfinite(box.upper[i])) box.upper[i] = M_PI;
      }
      arm.limits = box;
    }
  }
  rejectDegenerateGeometry(r, root, arm);
  if (root["controller"]) arm.sampling = readSamplingBlock(root["controller"], path);
  if (root["uncertainty"]) arm.uncertainty = readUncertainty(root["uncertainty"], path, arm.kind == ArmKind::planar);
  return arm;
}

Arm loadArmFile(const std::string& path) {
  return parseArmYaml(readInputFile(path, "", "arm file"), path);
}

}  // namespace ejtune
