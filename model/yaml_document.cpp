#include "model/yaml_document.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/yaml_alias_guard.hpp"

namespace ejtune {

namespace {

int lineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// Every mapping, at any depth, without recursion (the depth is the user's): a repeated plain key
// is an error at its second occurrence, named by its path ("joints.stiffness", "[0].qd"). Each
// node keeps its parent's index and its own step of the path, so the walk is linear in the nodes
// (a path string per node would cost the depth each time); the path is put together on an error.
struct Step {
  long parent;       // index into the steps, −1 at the root
  std::string name;  // ".key", "key" at the top, or "[k]"
};

std::string pathOf(const std::vector<Step>& steps, long at) {
  std::vector<const std::string*> names;
  for (; at >= 0; at = steps[at].parent) names.push_back(&steps[at].name);
  std::string path;
  for (auto it = names.rbegin(); it != names.rend(); ++it) path += **it;
  return path;
}

void rejectRepeatedKeys(const YAML::Node& root, const std::string& path) {
  std::vector<Step> steps;
  std::vector<std::pair<YAML::Node, long>> pending{{root, -1}};
  while (!pending.empty()) {
    const auto [node, at] = pending.back();
    pending.pop_back();
    if (static_cast<long>(steps.size()) > kMaxYamlNodes)  // YamlAliasGuard has counted them already
      throw InputError(path, lineOf(node), "",
                       "the document expands to more than " + std::to_string(kMaxYamlNodes) + " nodes");
    if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar()) continue;  // the readers refuse such keys with their own message
        const std::string key = entry.first.Scalar();
        steps.push_back({at, (at < 0 ? "" : ".") + key});
        if (!seen.insert(key).second)
          throw InputError(path, lineOf(entry.first), pathOf(steps, static_cast<long>(steps.size()) - 1),
                           "duplicate key (the mapping already has one)");
        pending.emplace_back(entry.second, static_cast<long>(steps.size()) - 1);
      }
    } else if (node.IsSequence()) {
      std::size_t k = 0;
      for (const auto& item : node) {
        steps.push_back({at, "[" + std::to_string(k++) + "]"});
        pending.emplace_back(item, static_cast<long>(steps.size()) - 1);
      }
    }
  }
}

}  // namespace

YAML::Node loadYamlDocument(const std::string& text, const std::string& path, const std::string& kind) {
  // The parser's events first (YamlAliasGuard): they say where each document starts and refuse
  // self-referencing aliases and alias bombs before anything is expanded. YAML::Load reads the
  // first document only. Not YAML::LoadAll: where the parser cannot go on (a stray ',' at the top)
  // it starts empty documents at the same place for ever (yaml-cpp 0.7, found by libFuzzer). At
  // most three are asked for.
  YAML::Node root;
  YamlAliasGuard guard(path, kMaxYamlNodes);
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (guard.documentStarts().size() < 3 && parser.HandleNextDocument(guard)) {
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "",
                     "not valid YAML (no field: the line is as close as the parser gets): " + e.msg);
  }
  const auto& marks = guard.documentStarts();
  for (std::size_t k = 1; k < marks.size(); ++k)
    if (marks[k].pos == marks[k - 1].pos)
      throw InputError(path, marks[k].line + 1, "",
                       "not valid YAML: the parser cannot read on from here (a stray ',' or the like; no field: "
                       "the line is as close as it gets)");
  if (marks.size() > 1)
    throw InputError(path, marks[1].line + 1, "",
                     "a second YAML document ('---' and what follows): a " + kind + " is one document");
  rejectRepeatedKeys(root, path);
  return root;
}

double readFiniteNumber(const YAML::Node& node, const std::string& path, const std::string& field) {
  const int line = node.Mark().line + 1;
  if (!node.IsScalar()) throw InputError(path, line, field, "must be a number");
  double v = 0.0;
  try {
    v = evaluateExpression(node.Scalar());
  } catch (const std::exception& e) {
    throw InputError(path, line, field, std::string("must be a number: ") + e.what());
  }
  if (!std::isfinite(v)) throw InputError(path, line, field, "must be finite");
  return v;
}

}  // namespace ejtune
