// Reading and writing files a hostile user points at (issue 15): input files must be regular and
// bounded (model/input_file.hpp), outputs appear whole or not at all (model/output_file.hpp),
// URDF text is measured flat before a recursive reader sees it (model/xml_shape.hpp), and the
// expression parser bounds its recursion (model/expression.hpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iterator>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/input_file.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "model/xml_shape.hpp"

namespace ejtune {
namespace {

namespace fs = std::filesystem;

class ScratchDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ejtune-files-test-" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

using InputFile = ScratchDir;

TEST_F(InputFile, ReadsARegularFileWhole) {
  std::ofstream(path("a.yaml"), std::ios::binary) << "name: x\n\0tail";
  EXPECT_EQ(readInputFile(path("a.yaml"), "--gains", "gains file"), std::string("name: x\n"));
}

TEST_F(InputFile, RefusesADirectoryADeviceALoopAndAMissingFile) {
  fs::create_directories(path("d"));
  EXPECT_NE(messageOf([&] { readInputFile(path("d"), "--gains", "gains file"); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(messageOf([&] { readInputFile("/dev/null", "--gains", "gains file"); }).find("is a device"),
            std::string::npos);
  fs::create_symlink(path("loop-b"), path("loop-a"));
  fs::create_symlink(path("loop-a"), path("loop-b"));
  EXPECT_NE(messageOf([&] { readInputFile(path("loop-a"), "", "arm file"); }).find("symbolic links"), std::string::npos);
  EXPECT_NE(messageOf([&] { readInputFile(path("none"), "", "arm file"); }).find("no such arm file"), std::string::npos);
}

TEST_F(InputFile, RefusesAFileOverTheCapNamingTheField) {
  { std::ofstream(path("big")) << ""; }
  fs::resize_file(path("big"), kMaxInputBytes + 1);  // sparse: no disk used
  const std::string m = messageOf([&] { readInputFile(path("big"), "--scenarios", "scenario file"); });
  EXPECT_NE(m.find("more than the limit"), std::string::npos) << m;
  EXPECT_NE(m.find("field '--scenarios'"), std::string::npos) << m;
  fs::resize_file(path("big"), kMaxInputBytes);  // exactly the cap is read
  EXPECT_EQ(readInputFile(path("big"), "", "arm file").size(), kMaxInputBytes);
}

using OutputFile = ScratchDir;

TEST_F(OutputFile, WritesAndReplacesWholeLeavingNoTemporary) {
  writeFileAtomically(path("out.json"), "first\n");
  writeFileAtomically(path("out.json"), "second\n");
  std::ifstream in(path("out.json"));
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "second\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // no temporary left
}

TEST_F(OutputFile, AFailedWriteNamesTheFile) {
  const std::string target = path("missing-dir/out.json");
  try {
    writeFileAtomically(target, "x");
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), target);
    EXPECT_NE(std::string(e.what()).find(target), std::string::npos);
  }
}

TEST(JsonText, ReplacesInvalidUtf8InsteadOfThrowing) {
  const nlohmann::json j = {{"name", std::string("bad\xff")}};
  EXPECT_EQ(jsonText(j, -1), "{\"name\":\"bad\xef\xbf\xbd\"}");  // U+FFFD in UTF-8
}

TEST(XmlShape, CountsDepthAndElementsWithoutRecursion) {
  // robot > link > visual (self-closing); the comment and the quoted '>' are no elements.
  const XmlShape s = measureXml("<?xml version=\"1.0\"?>\n<robot a=\">\">\n<!-- <x><y> -->\n<link><visual/></link>\n</robot>\n",
                                100);
  EXPECT_EQ(s.elements, 3);
  EXPECT_EQ(s.max_depth, 2);
  EXPECT_EQ(s.deepest_line, 4);
  EXPECT_EQ(s.count_line, 0);
  std::string deep;
  for (int k = 0; k < 100000; ++k) deep += "<a>";
  EXPECT_EQ(measureXml(deep, 1000000).max_depth, 100000);
  const XmlShape many = measureXml("<r>\n<a/>\n<a/>\n<a/>\n</r>\n", 3);
  EXPECT_EQ(many.count_line, 4);  // the fourth element, on line 4
}

// TinyXML (under urdfdom) is quadratic in the attributes of one element: they are counted first.
TEST(XmlShape, CountsTheMostAttributesOnOneElementAndItsLine) {
  const XmlShape s = measureXml("<robot name=\"a=b\">\n<link name='l' x=\"1\"\n y=\"2\"/>\n<joint a=\"1\"/>\n</robot>\n", 100);
  EXPECT_EQ(s.max_attributes, 3);  // '=' inside quotes is no attribute
  EXPECT_EQ(s.widest_line, 2);     // where the element starts
  std::string wide = "<robot";
  for (int k = 0; k < 100000; ++k) wide += " a" + std::to_string(k) + "=\"0\"";
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(measureXml(wide + ">\n</robot>\n", 100).max_attributes, 100000);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// TinyXML 2.6.2 (under urdfdom) reads past its buffer on malformed UTF-8 (urdf_fuzzer): a URDF's
// first ill-formed byte is found before, with its line and column.
TEST(Utf8Check, FindsTheFirstIllFormedSequenceWithItsLineAndColumn) {
  struct Case {
    std::string text;
    std::size_t offset;  // of the first ill-formed byte, by hand
    int line, column;
  };
  const std::vector<Case> cases = {
      {"<a>\n  \xff\n", 6, 2, 3},
      {"\xc0\xaf", 0, 1, 1},                   // overlong '/'
      {"\xc1\xbf", 0, 1, 1},                   // overlong U+007F
      {"x\xe0\x9f\xbf", 1, 1, 2},              // overlong U+07FF
      {"\xf0\x8f\xbf\xbf", 0, 1, 1},           // overlong U+FFFF
      {"\n\n\xed\xa0\x80", 2, 3, 1},           // U+D800, a surrogate
      {"\xf4\x90\x80\x80", 0, 1, 1},           // U+110000
      {"\xf5\x80\x80\x80", 0, 1, 1},
      {"\xc3\xa9\x80", 2, 1, 3},               // é, then a stray continuation byte
      {"ok \xe2\x89\xa4\n\xe2\x89", 7, 2, 1},  // ≤, then cut short by the end of the text
      {"\xe2 \n", 0, 1, 1},                    // cut short by a space
      {"\xf0\x9f\x98", 0, 1, 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.offset);
    const Utf8Problem p = findBadUtf8(c.text);
    ASSERT_TRUE(p.found);
    EXPECT_EQ(p.offset, c.offset);
    EXPECT_EQ(p.line, c.line);
    EXPECT_EQ(p.column, c.column);
    EXPECT_EQ(p.byte, static_cast<unsigned char>(c.text[c.offset]));
    EXPECT_STRNE(p.why, "");
  }
  EXPECT_STREQ(findBadUtf8("\xc0\xaf").why, "a byte that is never in UTF-8");
  EXPECT_STREQ(findBadUtf8("\xe0\x80\xaf").why, "an overlong form");
  EXPECT_STREQ(findBadUtf8("\xed\xbf\xbf").why, "a surrogate");
  EXPECT_STREQ(findBadUtf8("ab\xe2\x89").why, "a sequence cut short by the end of the file");
}

TEST(Utf8Check, AcceptsWellFormedTextInTimeLinearInItsSize) {
  // ≤ ° é, the first and last code points of each length, and the byte-order mark.
  EXPECT_FALSE(findBadUtf8("\xef\xbb\xbf<!-- \xe2\x89\xa4 \xc2\xb0 \xc3\xa9 -->\n\x7f \xc2\x80 \xdf\xbf \xe0\xa0\x80 "
                           "\xed\x9f\xbf \xee\x80\x80 \xef\xbf\xbf \xf0\x90\x80\x80 \xf4\x8f\xbf\xbf")
                   .found);
  EXPECT_FALSE(findBadUtf8("").found);
  std::string big;
  for (int k = 0; k < 1000000; ++k) big += "\xc3\xa9\xe2\x89\xa4\n";
  const auto start = std::chrono::steady_clock::now();
  const Utf8Problem p = findBadUtf8(big + "\xff");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
  EXPECT_EQ(p.line, 1000001);
  EXPECT_EQ(p.offset, big.size());
}

TEST(ExpressionDepth, NestingUpToTheLimitEvaluatesBeyondItIsAnError) {
  // Each '(' costs one level, and the outermost unary one more: 99 parentheses are the deepest.
  const auto nested = [](int k) { return std::string(k, '(') + "pi" + std::string(k, ')'); };
  EXPECT_DOUBLE_EQ(evaluateExpression(nested(kMaxExpressionDepth - 1)), M_PI);
  EXPECT_THROW(evaluateExpression(nested(kMaxExpressionDepth)), std::invalid_argument);
  EXPECT_DOUBLE_EQ(evaluateExpression(std::string(98, '-') + "1"), 1.0);  // 98 signs + the number's level
  try {
    evaluateExpression(std::string(60000, '-') + "1");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than 100"), std::string::npos);
    EXPECT_LT(std::string(e.what()).size(), 200u);  // quotes the start of the text only
  }
  EXPECT_THROW(evaluateList(std::string(120000, '(')), std::invalid_argument);
}

}  // namespace
}  // namespace ejtune
