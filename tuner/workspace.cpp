#include "tuner/workspace.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/yaml_document.hpp"

namespace ejtune {

namespace {

// Uniform in [0, 1) from the top 53 bits: the same numbers on every platform, unlike
// std::uniform_real_distribution, so a seed names the same pairs everywhere.
double unitDraw(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// One of q0 / qd: n ranges [lo, hi] with lo ≤ hi, each within the joint domain.
void readRanges(const YAML::Node& node, const std::string& path, const std::string& key, const WorkspaceBox& domain,
                Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
  const int n = static_cast<int>(domain.q0_lower.size());
  const int line = node.Mark().line + 1;
  if (!node.IsSequence() || static_cast<int>(node.size()) != n)
    throw InputError(path, line, key, "must be a list of " + std::to_string(n) + " ranges [lo, hi] (one per joint)");
  lower.resize(n);
  upper.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::string field = key + "[" + std::to_string(i) + "]";
    const YAML::Node range = node[i];
    if (!range.IsSequence() || range.size() != 2)
      throw InputError(path, range.Mark().line + 1, field, "must be a range [lo, hi] in rad");
    lower[i] = readFiniteNumber(range[0], path, field + "[0]");
    upper[i] = readFiniteNumber(range[1], path, field + "[1]");
    if (lower[i] > upper[i])
      throw InputError(path, range.Mark().line + 1, field, "lo must not exceed hi");
    if (lower[i] < domain.q0_lower[i] - 1e-12 || upper[i] > domain.q0_upper[i] + 1e-12)
      throw InputError(path, range.Mark().line + 1, field,
                       "must lie within the joint domain [" + std::to_string(domain.q0_lower[i]) + ", " +
                           std::to_string(domain.q0_upper[i]) + "] of joint " + std::to_string(i + 1));
  }
}

}  // namespace

WorkspaceBox jointDomainBox(const Arm& arm) {
  const int n = arm.dof();
  WorkspaceBox box;
  box.q0_lower = Eigen::VectorXd::Constant(n, -M_PI);
  box.q0_upper = Eigen::VectorXd::Constant(n, M_PI);
  if (arm.limits) box.q0_lower = arm.limits->lower, box.q0_upper = arm.limits->upper;
  box.qd_lower = box.q0_lower;
  box.qd_upper = box.q0_upper;
  return box;
}

WorkspaceBox readWorkspaceFile(const std::string& path, const Arm& arm) {
  const std::string text = readInputFile(path, "--workspace", "workspace file");
  const YAML::Node root = loadYamlDocument(text, path, "workspace file");
  if (!root.IsMap())
    throw InputError(path, root.Mark().line + 1, "", "a workspace file is a mapping {q0: [[lo, hi], ..], qd: [[lo, hi], ..]}");
  for (const auto& item : root) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : "";
    if (key != "q0" && key != "qd")
      throw InputError(path, item.first.Mark().line + 1, key, "unknown key (q0, qd expected)");
  }
  const WorkspaceBox domain = jointDomainBox(arm);
  WorkspaceBox box;
  box.source = path;
  for (const char* key : {"q0", "qd"})
    if (!root[key]) throw InputError(path, root.Mark().line + 1, key, "is required");
  readRanges(root["q0"], path, "q0", domain, box.q0_lower, box.q0_upper);
  readRanges(root["qd"], path, "qd", domain, box.qd_lower, box.qd_upper);
  return box;
}

std::vector<Scenario> workspaceSample(const WorkspaceBox& box, int count, std::uint64_t seed, const std::string& prefix) {
  const int n = static_cast<int>(box.q0_lower.size());
  std::mt19937_64 rng(seed);
  std::vector<Scenario> scenarios;
  for (int k = 0; k < count; ++k) {
    Scenario s;
    s.q0.resize(n);
    s.qd.resize(n);
    for (int i = 0; i < n; ++i) s.q0[i] = box.q0_lower[i] + (box.q0_upper[i] - box.q0_lower[i]) * unitDraw(rng);
    for (int i = 0; i < n; ++i) s.qd[i] = box.qd_lower[i] + (box.qd_upper[i] - box.qd_lower[i]) * unitDraw(rng);
    s.origin = prefix + ":" + std::to_string(seed) + "#" + std::to_string(k + 1);
    scenarios.push_back(std::move(s));
  }
  return scenarios;
}

}  // namespace ejtune
