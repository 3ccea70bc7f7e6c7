#include "analysis/gain_set.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>

#include "model/sampling_rules.hpp"
#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/output_file.hpp"
#include "model/yaml_document.hpp"

namespace ejtune {

namespace {

double readNumber(const YAML::Node& node, const std::string& path, const std::string& field) {
  try {
    const double v = evaluateExpression(node.Scalar());
    return v;
  } catch (const std::exception& e) {
    throw InputError(path, node.Mark().line + 1, field, std::string("must be a number: ") + e.what());
  }
}

Eigen::VectorXd readVector(const YAML::Node& node, const std::string& path,
                           const std::string& field, int n) {
  if (node.IsScalar()) return Eigen::VectorXd::Constant(n, readNumber(node, path, field));
  if (!node.IsSequence() || static_cast<int>(node.size()) != n)
    throw InputError(path, node.Mark().line + 1, field,
                     "must be a number or a list of " + std::to_string(n) + " numbers");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = readNumber(node[i], path, field + "[" + std::to_string(i) + "]");
  return v;
}

// readVector, each entry positive and finite.
Eigen::VectorXd readPositiveVector(const YAML::Node& node, const std::string& path, const std::string& field, int n) {
  const Eigen::VectorXd v = readVector(node, path, field, n);
  for (int i = 0; i < n; ++i)
    if (!(v[i] > 0.0) || !std::isfinite(v[i]))
      throw InputError(path, node.Mark().line + 1, field + "[" + std::to_string(i) + "]", "must be positive and finite");
  return v;
}

}  // namespace

GainSet readGainSet(const std::string& path, int n) {
  const std::string text = readInputFile(path, "--gains", "gains file");
  const YAML::Node root = loadYamlDocument(text, path, "gains file");
  if (!root.IsMap()) throw InputError(path, 1, "", "a gains file must be a YAML mapping");
  const std::set<std::string> allowed = {"kp", "kd", "beta", "gamma", "trigger", "period",
                                         "threshold", "min_dwell", "ramp", "ramp_speed", "arm", "stiffness", "mode", "controller"};
  for (const auto& entry : root) {
    if (!entry.first.IsScalar())
      throw InputError(path, entry.first.Mark().line + 1, "", "keys must be plain names, not a list or a mapping");
    const std::string key = entry.first.Scalar();
    if (!allowed.count(key))
      throw InputError(path, entry.first.Mark().line + 1, key, "unknown key in a gains file");
  }
  GainSet set;
  for (const char* key : {"kp", "kd", "beta"})
    if (!root[key]) throw InputError(path, 0, key, "is required in a gains file");
  set.gains.kp = readVector(root["kp"], path, "kp", n);
  set.gains.kd = readVector(root["kd"], path, "kd", n);
  set.gains.beta = readNumber(root["beta"], path, "beta");
  if (!(set.gains.beta > 0.0)) throw InputError(path, root["beta"].Mark().line + 1, "beta", "must be positive");
  if (root["gamma"] && !root["gamma"].IsNull()) set.gamma = readNumber(root["gamma"], path, "gamma");
  if (root["trigger"]) {
    if (!root["trigger"].IsScalar())
      throw InputError(path, root["trigger"].Mark().line + 1, "trigger", "must be timer, velocity or either");
    const std::string kind = root["trigger"].Scalar();
    if (const auto named = triggerKindNamed(kind)) set.trigger.kind = *named;
    else throw InputError(path, root["trigger"].Mark().line + 1, "trigger", "must be timer, velocity or either");
  }
  auto optional = [&](const char* key, double& target) {
    if (root[key] && !root[key].IsNull()) target = readNumber(root[key], path, key);
  };
  optional("period", set.trigger.period);
  optional("threshold", set.trigger.threshold);
  optional("min_dwell", set.trigger.min_dwell);
  optional("ramp", set.ramp);
  // Checked here, so that the message names this file and line, not the flag of the same name.
  auto check = [&](const char* key, bool ok, const std::string& what) {
    if (!ok) throw InputError(path, root[key].Mark().line + 1, key, what);
  };
  check("kp", (set.gains.kp.array() > 0).all(), "K_P must be positive");
  check("kd", (set.gains.kd.array() >= 0).all(), "K_D must be non-negative");
  if (root["period"] && !root["period"].IsNull())
    check("period", set.trigger.period >= kShortestPeriod,
          "must be at least " + std::to_string(kShortestPeriod) + " s (one servo cycle), got " + root["period"].Scalar());
  if (root["threshold"] && !root["threshold"].IsNull())
    check("threshold", set.trigger.threshold > 0, "must be positive");
  if (root["min_dwell"] && !root["min_dwell"].IsNull())
    check("min_dwell", set.trigger.min_dwell >= 0, "must be non-negative");
  if (root["ramp"] && !root["ramp"].IsNull()) check("ramp", set.ramp >= 0, "must be non-negative");
  if (root["ramp_speed"] && !root["ramp_speed"].IsNull())
    set.ramp_speed = readPositiveVector(root["ramp_speed"], path, "ramp_speed", n);
  // What a tune.json says beside its gains, allowed so that one can be pasted in: not used,
  // but checked, so that a typo there is not taken for information.
  if (root["arm"] && !root["arm"].IsScalar())
    throw InputError(path, root["arm"].Mark().line + 1, "arm", "must be the arm's name (a string)");
  if (root["mode"] && !(root["mode"].IsScalar() && (root["mode"].Scalar() == "strict" || root["mode"].Scalar() == "relaxed")))
    throw InputError(path, root["mode"].Mark().line + 1, "mode", "must be strict or relaxed");
  if (root["stiffness"]) (void)readPositiveVector(root["stiffness"], path, "stiffness", n);
  // The controller the gains were tuned for: `continuous`, or an arm file's controller: block.
  if (const YAML::Node block = root["controller"]) {
    if (block.IsScalar() && block.Scalar() == "continuous") set.sampling = Sampling{};
    else if (block.IsMap()) set.sampling = readSamplingBlock(block, path);
    else throw InputError(path, block.Mark().line + 1, "controller", "must be 'continuous' or a controller: mapping (SPEC §9)");
  }
  return set;
}

void writeGainSet(const std::string& path, const GainSet& set) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);  // round-trips every double: a re-read file gives the same run
  auto vec = [&](const Eigen::VectorXd& v) {
    out << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < v.size(); ++i) out << v[i];
    out << YAML::EndSeq;
  };
  out << YAML::BeginMap;
  out << YAML::Key << "kp" << YAML::Value;
  vec(set.gains.kp);
  out << YAML::Key << "kd" << YAML::Value;
  vec(set.gains.kd);
  out << YAML::Key << "beta" << YAML::Value << set.gains.beta;
  if (set.gamma) out << YAML::Key << "gamma" << YAML::Value << *set.gamma;
  out << YAML::Key << "trigger" << YAML::Value << toString(set.trigger.kind);
  out << YAML::Key << "period" << YAML::Value << set.trigger.period;
  out << YAML::Key << "threshold" << YAML::Value << set.trigger.threshold;
  out << YAML::Key << "min_dwell" << YAML::Value << set.trigger.min_dwell;
  out << YAML::Key << "ramp" << YAML::Value << set.ramp;
  if (set.ramp_speed.size()) {
    out << YAML::Key << "ramp_speed" << YAML::Value;
    vec(set.ramp_speed);
  }
  if (set.sampling) {
    out << YAML::Key << "controller" << YAML::Value;
    const Sampling& s = *set.sampling;
    if (!s.sampled()) out << "continuous";
    else
      out << YAML::Flow << YAML::BeginMap << YAML::Key << "rate" << YAML::Value << s.rate << YAML::Key << "delay"
          << YAML::Value << s.delay << YAML::Key << "velocity_filter" << YAML::Value << s.velocity_filter
          << YAML::Key << "position_noise" << YAML::Value << s.position_noise << YAML::Key << "quantization"
          << YAML::Value << s.quantization << YAML::EndMap;
  }
  out << YAML::EndMap;
  writeFileAtomically(path, std::string(out.c_str()) + "\n");
}

std::optional<OptionProblem> GainSet::problem() const {
  if ((gains.kp.array() <= 0).any() || gains.kp.hasNaN()) return OptionProblem{"gains.kp", "kp", "K_P must be positive"};
  if ((gains.kd.array() < 0).any() || gains.kd.hasNaN()) return OptionProblem{"gains.kd", "kd", "K_D must be non-negative"};
  if (!(gains.beta > 0)) return OptionProblem{"gains.beta", "beta", "β must be positive"};
  if (gamma && !std::isfinite(*gamma)) return OptionProblem{"gamma", "gamma", "must be a finite number"};
  if (!(trigger.period > 0)) return OptionProblem{"trigger.period", "period", "must be positive"};
  if (trigger.period < kShortestPeriod)
    return OptionProblem{"trigger.period", "period",
                         "must be at least 0.001 s (one servo cycle); shorter periods are below what the simulation "
                         "resolves and would need a step per period"};
  if (!(trigger.threshold > 0)) return OptionProblem{"trigger.threshold", "threshold", "must be positive"};
  if (!(trigger.min_dwell >= 0)) return OptionProblem{"trigger.min_dwell", "min-dwell", "must be non-negative"};
  if (!(ramp >= 0)) return OptionProblem{"ramp", "ramp", "must be non-negative"};
  for (int i = 0; i < ramp_speed.size(); ++i)
    if (!(ramp_speed[i] > 0)) return OptionProblem{"ramp_speed", "ramp-speed", "every entry must be positive"};
  return std::nullopt;
}

}  // namespace ejtune
