#include "model/yaml_document.hpp"

#include <set>
#include <vector>

#include "model/input_error.hpp"

namespace ejtune {

namespace {

int lineOf(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// Every mapping, at any depth, without recursion (the depth is the user's): a repeated plain key
// is an error at its second occurrence.
void rejectRepeatedKeys(const YAML::Node& root, const std::string& path) {
  std::vector<YAML::Node> pending{root};
  long visited = 0;
  while (!pending.empty()) {
    const YAML::Node node = pending.back();
    pending.pop_back();
    if (++visited > kMaxYamlNodes)
      throw InputError(path, lineOf(node), "",
                       "the document expands to more than " + std::to_string(kMaxYamlNodes) +
                           " nodes (aliases repeating aliases?)");
    if (node.IsMap()) {
      std::set<std::string> seen;
      for (const auto& entry : node) {
        if (entry.first.IsScalar() && !seen.insert(entry.first.Scalar()).second)
          throw InputError(path, lineOf(entry.first), entry.first.Scalar(),
                           "duplicate key (the mapping already has one)");
        pending.push_back(entry.first);
        pending.push_back(entry.second);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) pending.push_back(item);
    }
  }
}

}  // namespace

YAML::Node loadYamlDocument(const std::string& text, const std::string& path, const std::string& kind) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path, e.mark.line + 1, "",
                     "not valid YAML (no field: the line is as close as the parser gets): " + e.msg);
  }
  if (documents.empty()) return YAML::Node();
  if (documents.size() > 1)
    throw InputError(path, lineOf(documents[1]), "",
                     "a second YAML document ('---' and what follows): a " + kind + " is one document");
  rejectRepeatedKeys(documents[0], path);
  return documents[0];
}

}  // namespace ejtune
