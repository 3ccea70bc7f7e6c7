// One YAML input document (model/yaml_document.hpp): what yaml-cpp lets through silently — a key
// given twice, a second document — is an InputError at the line where it happens; aliases that
// refer to themselves or multiply a short text are refused at the alias, before anything expands
// them (issue 25: `a: &a [*a]` hung simulate and alpha).
#include "model/yaml_document.hpp"

#include <gtest/gtest.h>

#include <string>

#include "model/input_error.hpp"

namespace {

using ejtune::InputError;
using ejtune::loadYamlDocument;

struct Refusal {
  int line;
  std::string field, what;
};

Refusal refusal(const std::string& text) {
  try {
    loadYamlDocument(text, "in.yaml", "test file");
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "in.yaml");
    return {e.line(), e.field(), e.what()};
  }
  ADD_FAILURE() << "accepted: " << text;
  return {};
}

TEST(YamlDocument, OneDocumentIsReturnedAsParsed) {
  const YAML::Node root = loadYamlDocument("---\na: 1\nb: [2, 3]\n...\n", "in.yaml", "test file");
  ASSERT_TRUE(root.IsMap());
  EXPECT_EQ(root["a"].as<int>(), 1);
  EXPECT_EQ(root["b"].size(), 2u);
  EXPECT_TRUE(loadYamlDocument("", "in.yaml", "test file").IsNull());
  EXPECT_TRUE(loadYamlDocument("# only a comment\n", "in.yaml", "test file").IsNull());
}

TEST(YamlDocument, ARepeatedKeyAtAnyDepthIsRefusedAtItsSecondLine) {
  Refusal r = refusal("a: 1\nb: 2\na: 3\n");
  EXPECT_EQ(r.line, 3);
  EXPECT_EQ(r.field, "a");
  EXPECT_NE(r.what.find("duplicate key"), std::string::npos) << r.what;
  // Inside a list of mappings, on line 4; a flow mapping on line 2.
  r = refusal("list:\n  - {x: 1}\n  - x: 1\n    x: 2\n");
  EXPECT_EQ(r.line, 4);
  EXPECT_EQ(r.field, "list[1].x");
  r = refusal("top:\n  inner: {k: 1, j: 2, k: 3}\n");
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(r.field, "top.inner.k");
  // The same key in two different mappings is not a repetition.
  EXPECT_NO_THROW(loadYamlDocument("a: {k: 1}\nb: {k: 2}\n", "in.yaml", "test file"));
}

TEST(YamlDocument, ASecondDocumentIsRefusedWhereItStarts) {
  const Refusal r = refusal("a: 1\n---\nb: 2\n");
  EXPECT_EQ(r.line, 2);  // the "---"
  EXPECT_NE(r.what.find("a test file is one document"), std::string::npos) << r.what;
}

// yaml-cpp's YAML::Load takes "," for an empty document, and LoadAll then loops for ever on it
// (found by libFuzzer): here it is a syntax error at its line, and the call returns.
TEST(YamlDocument, AStrayCommaIsASyntaxErrorNotAnEmptyDocumentOrAHang) {
  for (const auto& [text, line] : {std::pair<std::string, int>{",", 1}, {",\xc1", 1}, {"[1, 2]\n,\n", 2}}) {
    SCOPED_TRACE(text);
    const Refusal r = refusal(text);
    EXPECT_EQ(r.line, line);
    EXPECT_NE(r.what.find("cannot read on"), std::string::npos) << r.what;
  }
}

TEST(YamlDocument, SyntaxErrorsSayTheLineIsTheParsersBest) {
  const Refusal r = refusal("a: 1\nb: [2\n");
  EXPECT_GE(r.line, 2);
  EXPECT_EQ(r.field, "");
  EXPECT_NE(r.what.find("as close as the parser gets"), std::string::npos) << r.what;
}

TEST(YamlDocument, AliasesThatMultiplyAreRefusedByCount) {
  // Ten levels of ten aliases each: 10^10 nodes if walked, a few hundred bytes of text.
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level <= 10; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    text += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  const Refusal r = refusal(text);
  EXPECT_NE(r.what.find("more than " + std::to_string(ejtune::kMaxYamlNodes) + " nodes"), std::string::npos) << r.what;
  // At the alias that passes the limit: levels 0..5 make 1.2e6 nodes, level 6's first alias *l5
  // 1.1e6 more.
  EXPECT_EQ(r.line, 7);
  EXPECT_EQ(r.field, "l6[0]");
  EXPECT_NE(r.what.find("the alias *l5"), std::string::npos) << r.what;
}

TEST(YamlDocument, ASelfReferencingAliasIsRefusedAtItsLineAndField) {
  Refusal r = refusal("name: x\na: &a [*a]\n");
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(r.field, "a[0]");
  EXPECT_NE(r.what.find("the alias *a stands inside the node it names"), std::string::npos) << r.what;
  // Through a mapping, two levels down, and in a block list.
  r = refusal("top: &t\n  inner:\n    k: [1, *t]\n");
  EXPECT_EQ(r.line, 3);
  EXPECT_EQ(r.field, "top.inner.k[1]");
  r = refusal("links:\n  - &l {length: 1}\n  - {length: 1, child: *l}\n  - &m [2, *m]\n");
  EXPECT_EQ(r.line, 4);
  EXPECT_EQ(r.field, "links[2][1]");
}

TEST(YamlDocument, AliasesThatRepeatAFiniteNodeAreRead) {
  const YAML::Node root =
      loadYamlDocument("ones: &ones [1, 1, 1]\nstiffness: *ones\nlinks: [&l {m: 2}, *l, *l]\n", "in.yaml", "test file");
  EXPECT_EQ(root["stiffness"].size(), 3u);
  EXPECT_EQ(root["links"][2]["m"].as<int>(), 2);
  // An anchor given again names the newer node from there on.
  const YAML::Node again = loadYamlDocument("a: &x [1]\nb: *x\nc: &x [2, 3]\nd: *x\n", "in.yaml", "test file");
  EXPECT_EQ(again["b"].size(), 1u);
  EXPECT_EQ(again["d"].size(), 2u);
  // Inside the node of its new anchor the name is that node already (as yaml-cpp reads it): a cycle.
  EXPECT_NE(refusal("a: &x [1]\nb: &x [*x]\n").what.find("self-reference"), std::string::npos);
}

}  // namespace
