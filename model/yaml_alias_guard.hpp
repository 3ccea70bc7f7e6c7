// Aliases bounded before anything expands them (issue 25). yaml-cpp builds an alias as a shared
// node, so a self-reference (`a: &a [*a]`) becomes a cycle and ten lines of aliases repeating
// aliases (a "billion laughs") become 10^10 nodes for whoever walks them. This handler sees the
// parser's events of one document, where nothing is expanded yet, and counts what the document
// would expand to: an alias to a node it sits inside, or an alias that takes the expansion past
// the limit, is an InputError at the alias's line and field.
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>

#include <map>
#include <set>
#include <string>
#include <vector>

namespace ejtune {

class YamlAliasGuard final : public YAML::EventHandler {
 public:
  /// `path` names the file in messages; a document expanding to more than `max_nodes` nodes is refused.
  YamlAliasGuard(std::string path, long max_nodes) : path_(std::move(path)), max_nodes_(max_nodes) {}

  /// Where each document started, in order.
  const std::vector<YAML::Mark>& documentStarts() const { return starts_; }

  void OnDocumentStart(const YAML::Mark& mark) override;
  void OnDocumentEnd() override {}
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor, 1, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override;
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string& value) override {
    leaf(mark, anchor, 1, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {  // an open sequence or mapping
    bool map = false;
    bool expect_key = true;  ///< mapping: the next node is a key
    std::string key;         ///< mapping: the key whose value comes now
    long index = 0;          ///< sequence: the index of the next item
    YAML::anchor_t anchor = YAML::NullAnchor;
    long size = 1;           ///< nodes it expands to so far (itself included)
  };

  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long size, const std::string& text);
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map);
  void close();
  void count(const YAML::Mark& mark, long size, const std::string& alias);
  void named(YAML::anchor_t anchor);
  void finished(const std::string& text, long size);
  std::string field() const;

  std::string path_;
  long max_nodes_;
  std::vector<YAML::Mark> starts_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, long> sizes_;         ///< closed anchors: the nodes they expand to
  std::map<YAML::anchor_t, std::string> names_;  ///< every anchor's name
  std::set<YAML::anchor_t> open_;                ///< anchors whose node is still being read
  std::string anchor_name_;                      ///< the name of the anchor the next node carries
  long total_ = 0;                               ///< nodes of this document, aliases expanded
};

}  // namespace ejtune
