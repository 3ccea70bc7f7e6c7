#include "tuner/scenario_set.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>

#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/output_file.hpp"
#include "model/yaml_document.hpp"
#include "tuner/workspace.hpp"

namespace ejtune {

namespace {

Eigen::VectorXd readVector(const YAML::Node& node, const std::string& path, const std::string& field, int n) {
  const int line = node.Mark().line + 1;
  if (!node.IsSequence() || static_cast<int>(node.size()) != n)
    throw InputError(path, line, field, "must be a list of " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = readFiniteNumber(node[i], path, field + "[" + std::to_string(i) + "]");
  return v;
}

}  // namespace

std::vector<Scenario> readScenarioFile(const std::string& path, int n) {
  const std::string text = readInputFile(path, "--scenarios", "scenario file");
  const YAML::Node root = loadYamlDocument(text, path, "scenario file");
  if (!root.IsSequence() || root.size() == 0)
    throw InputError(path, root.Mark().line + 1, "", "a scenario file is a non-empty list of {q0, qd}");
  if (root.size() > static_cast<std::size_t>(kMaxScenarios))
    throw InputError(path, root.Mark().line + 1, "", "at most " + std::to_string(kMaxScenarios) +
                                                         " scenarios (each is a full simulation), the file has " +
                                                         std::to_string(root.size()));
  std::vector<Scenario> scenarios;
  for (std::size_t k = 0; k < root.size(); ++k) {
    const YAML::Node entry = root[k];
    const int line = entry.Mark().line + 1;
    const std::string where = "[" + std::to_string(k) + "]";
    if (!entry.IsMap()) throw InputError(path, line, where, "each scenario is a map {q0: [...], qd: [...]}");
    for (const auto& item : entry) {
      if (!item.first.IsScalar())
        throw InputError(path, item.first.Mark().line + 1, where, "keys must be q0 or qd, not a list or a mapping");
      const std::string key = item.first.Scalar();
      if (key != "q0" && key != "qd")
        throw InputError(path, item.first.Mark().line + 1, where + "." + key, "unknown key (q0, qd expected)");
    }
    for (const char* key : {"q0", "qd"})
      if (!entry[key]) throw InputError(path, line, where + "." + key, "is required");
    scenarios.push_back({readVector(entry["q0"], path, where + ".q0", n),
                         readVector(entry["qd"], path, where + ".qd", n),
                         "file:" + std::to_string(line)});
  }
  return scenarios;
}

void writeScenarioFile(const std::string& path, const std::vector<Scenario>& scenarios) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginSeq;
  auto vec = [&](const Eigen::VectorXd& v) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < v.size(); ++i) out << v[i];
    out << YAML::EndSeq;
  };
  for (const Scenario& s : scenarios) {
    out << YAML::BeginMap << YAML::Key << "q0" << YAML::Value;
    vec(s.q0);
    out << YAML::Key << "qd" << YAML::Value;
    vec(s.qd);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  writeFileAtomically(path, std::string(out.c_str()) + "\n");
}

std::vector<Scenario> randomScenarios(const Arm& arm, int count, std::uint64_t seed) {
  return workspaceSample(jointDomainBox(arm), count, seed);
}

Scenario seedScenario() {
  return {Eigen::Vector3d(-M_PI / 2, 0.0, 0.0), Eigen::Vector3d(M_PI / 4, 0.0, M_PI / 2), "seed"};
}

std::vector<Scenario> resolveScenarios(const ScenarioRequest& request, const Arm& arm) {
  const int n = arm.dof();
  if (request.q0.has_value() != request.qd.has_value())
    throw InputError(request.q0 ? "--qd" : "--q0", 0, request.q0 ? "--qd" : "--q0",
                     "--q0 and --qd go together (one scenario)");
  if (!request.file.empty() && request.random)
    throw InputError("--random", 0, "--random", "give either --scenarios FILE or --random N, not both");
  if (request.random && *request.random < 0)
    throw InputError("--random", 0, "--random", "must be a non-negative count");
  if (request.random && *request.random > kMaxScenarios)
    throw InputError("--random", 0, "--random",
                     "at most " + std::to_string(kMaxScenarios) + " scenarios (each is a full simulation), got " +
                         std::to_string(*request.random));
  std::vector<Scenario> set;
  if (request.q0) set.push_back({*request.q0, *request.qd, "given"});
  if (!request.file.empty()) {
    for (auto& s : readScenarioFile(request.file, n)) set.push_back(std::move(s));
  } else if (request.random) {
    const WorkspaceBox box = request.box.value_or(jointDomainBox(arm));
    for (auto& s : workspaceSample(box, *request.random, request.seed)) set.push_back(std::move(s));
  } else if (set.empty()) {
    if (n == 3)
      set.push_back(seedScenario());
    else
      set = workspaceSample(request.box.value_or(jointDomainBox(arm)), kDefaultRandomScenarios, request.seed);
  }
  if (set.empty()) throw InputError("--random", 0, "--random", "the scenario set is empty");
  return set;
}

std::vector<Scenario> heldOutScenarios(const Arm& arm, int count, std::uint64_t tuning_seed) {
  auto set = randomScenarios(arm, count, tuning_seed + 1);
  for (auto& s : set) s.origin = "held-out:" + s.origin;
  return set;
}

}  // namespace ejtune
