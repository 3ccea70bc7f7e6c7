#include "model/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "model/expression.hpp"
#include "model/input_error.hpp"

namespace ejtune {

namespace {

// Where each document starts, from the parser's events (nothing else is kept).
struct DocumentStarts final : YAML::EventHandler {
  std::vector<YAML::Mark> marks;
  void OnDocumentStart(const YAML::Mark& mark) override { marks.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

int lineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// Every mapping, at any depth, without recursion (the depth is the user's): a repeated plain key
// is an error at its second occurrence, named by its path ("joints.stiffness", "[0].qd").
void rejectRepeatedKeys(const YAML::Node& root, const std::string& path) {
  std::vector<std::pair<YAML::Node, std::string>> pending{{root, ""}};
  long visited = 0;
  while (!pending.empty()) {
    const auto [node, where] = pending.back();
    pending.pop_back();
    if (++visited > kMaxYamlNodes)
      throw InputError(path, lineOf(node), "",
                       "the document expands to more than " + std::to_string(kMaxYamlNodes) +
                           " nodes (aliases repeating aliases?)");
    if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& entry : node) {
        if (!entry.first.IsScalar()) continue;  // the readers refuse such keys with their own message
        const std::string key = entry.first.Scalar();
        const std::string field = where.empty() ? key : where + "." + key;
        if (!seen.insert(key).second)
          throw InputError(path, lineOf(entry.first), field, "duplicate key (the mapping already has one)");
        pending.emplace_back(entry.second, field);
      }
    } else if (node.IsSequence()) {
      std::size_t k = 0;
      for (const auto& item : node) pending.emplace_back(item, where + "[" + std::to_string(k++) + "]");
    }
  }
}

}  // namespace

YAML::Node loadYamlDocument(const std::string& text, const std::string& path, const std::string& kind) {
  // YAML::Load reads the first document only; the parser's events show what follows. Not
  // YAML::LoadAll: where the parser cannot go on (a stray ',' at the top) it starts empty documents
  // at the same place for ever (yaml-cpp 0.7, found by libFuzzer). At most three are asked for.
  YAML::Node root;
  DocumentStarts starts;
  try {
    root = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (starts.marks.size() < 3 && parser.HandleNextDocument(starts)) {
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "",
                     "not valid YAML (no field: the line is as close as the parser gets): " + e.msg);
  }
  const auto& marks = starts.marks;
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
