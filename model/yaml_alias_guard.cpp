#include "model/yaml_alias_guard.hpp"

#include "model/input_error.hpp"

namespace ejtune {

void YamlAliasGuard::OnDocumentStart(const YAML::Mark& mark) {
  starts_.push_back(mark);
  stack_.clear();  // anchors belong to one document
  sizes_.clear();
  names_.clear();
  open_.clear();
  anchor_name_.clear();
  total_ = 0;
}

void YamlAliasGuard::OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) {
  const auto name = names_.find(anchor);
  const std::string alias = "*" + (name == names_.end() ? std::string("?") : name->second);
  anchor_name_.clear();
  if (open_.count(anchor))
    throw InputError(path_, mark.line + 1, field(),
                     "the alias " + alias + " stands inside the node it names (a self-reference: it would expand "
                     "for ever)");
  const auto size = sizes_.find(anchor);
  const long nodes = size == sizes_.end() ? 1 : size->second;  // yaml-cpp refuses an unknown anchor itself
  count(mark, nodes, alias);
  finished(alias, nodes);
}

void YamlAliasGuard::leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long size, const std::string& text) {
  count(mark, size, "");
  named(anchor);
  if (anchor != YAML::NullAnchor) sizes_[anchor] = size;
  finished(text, size);
}

void YamlAliasGuard::open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
  count(mark, 1, "");
  named(anchor);
  Frame frame;
  frame.map = map;
  frame.anchor = anchor;
  stack_.push_back(std::move(frame));
  if (anchor != YAML::NullAnchor) open_.insert(anchor);
}

void YamlAliasGuard::close() {
  if (stack_.empty()) return;
  const Frame frame = std::move(stack_.back());
  stack_.pop_back();
  if (frame.anchor != YAML::NullAnchor) {
    open_.erase(frame.anchor);
    sizes_[frame.anchor] = frame.size;
  }
  finished("?", frame.size);  // as a key: not a plain name (the readers refuse it)
}

// The document's expansion grows by `size` nodes here.
void YamlAliasGuard::count(const YAML::Mark& mark, long size, const std::string& alias) {
  total_ += size;
  if (total_ <= max_nodes_) return;
  const std::string limit = std::to_string(max_nodes_);
  throw InputError(path_, mark.line + 1, field(),
                   alias.empty() ? "the document has more than " + limit + " nodes"
                                 : "the alias " + alias + " expands the document to more than " + limit +
                                       " nodes (aliases repeating aliases: refused before expanding them)");
}

void YamlAliasGuard::named(YAML::anchor_t anchor) {
  if (anchor != YAML::NullAnchor) names_[anchor] = anchor_name_;
  anchor_name_.clear();
}

// A node of `size` expanded nodes is complete: it is the key or the value of the mapping around
// it, or the next item of its sequence.
void YamlAliasGuard::finished(const std::string& text, long size) {
  if (stack_.empty()) return;
  Frame& parent = stack_.back();
  parent.size += size;
  if (!parent.map) {
    ++parent.index;
  } else if (parent.expect_key) {
    parent.key = text;
    parent.expect_key = false;
  } else {
    parent.expect_key = true;
  }
}

// Where the parser is, as the readers name fields: "joints.stiffness[2]", "[0].qd".
std::string YamlAliasGuard::field() const {
  std::string where;
  for (const Frame& f : stack_) {
    if (!f.map) where += "[" + std::to_string(f.index) + "]";
    else if (!f.expect_key) where += (where.empty() ? "" : ".") + f.key;
  }
  return where;
}

}  // namespace ejtune
