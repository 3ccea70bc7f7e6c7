// Rewriting an arm file's stiffness and uncertainty (model/arm_rewrite.hpp).
#include "model/arm_rewrite.hpp"

#include <filesystem>
#include <stdexcept>

#include "model/input_file.hpp"
#include "model/text_format.hpp"
#include "model/yaml_document.hpp"

namespace ejtune {
namespace {

// Ten significant digits: far beyond what an identified value is known to, short enough to read
// (every value written is finite: the file is read back as an arm file before it is written).
std::string number(double x) { return formatNumber(x, 10); }

YAML::Node flowSequence(const Eigen::VectorXd& v) {
  YAML::Node node(YAML::NodeType::Sequence);
  for (int i = 0; i < v.size(); ++i) node.push_back(number(v[i]));
  node.SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

YAML::Node uncertaintyNode(const Uncertainty& u) {
  YAML::Node node(YAML::NodeType::Map);
  if (u.payload) {
    YAML::Node payload(YAML::NodeType::Map);
    payload["mass"] = flowSequence(Eigen::Vector2d(u.payload->mass_lower, u.payload->mass_upper));
    if (u.payload->at.size() > 0) payload["at"] = flowSequence(u.payload->at);
    payload.SetStyle(YAML::EmitterStyle::Flow);
    node["payload"] = payload;
  }
  node["stiffness"] = number(u.stiffness_tolerance);
  node["mass"] = number(u.mass_tolerance);
  return node;
}

}  // namespace

std::string rewriteArmFile(const Arm& arm, const Eigen::VectorXd& stiffness, const Uncertainty& uncertainty,
                           const std::vector<std::string>& header) {
  if (arm.source_file.empty()) throw std::invalid_argument("rewriteArmFile: the arm was not read from a file");
  if (stiffness.size() != arm.dof()) throw std::invalid_argument("rewriteArmFile: one stiffness per joint");
  YAML::Node root = loadYamlDocument(readInputFile(arm.source_file, "ARM", "arm file"), arm.source_file, "arm file");
  root["joints"]["stiffness"] = flowSequence(stiffness);
  if (uncertainty.empty()) root.remove("uncertainty");
  else root["uncertainty"] = uncertaintyNode(uncertainty);
  if (root["urdf"]) root["urdf"] = std::filesystem::absolute(arm.urdf_file).lexically_normal().string();
  YAML::Emitter out;
  out << root;
  std::string text;
  for (const auto& line : header) text += "# " + line + "\n";
  return text + out.c_str() + "\n";
}

}  // namespace ejtune
