// Pages and figures: base64 against RFC 4648's test vectors, escaping, a figure rendered by
// gnuplot into a real SVG and a PNG of the asked size, and the missing-gnuplot path.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "reports/figure.hpp"
#include "reports/report_page.hpp"

namespace ejtune {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("ejtune-page-test-" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

Figure lineFigure() {
  Figure f;
  f.name = "line";
  f.caption = "a straight line";
  f.width = 640;
  f.height = 400;
  f.data = {{"line.dat", "# t y\n0 0\n1 2\n2 4\n"}};
  f.body = "set xlabel 't [s]'\nplot 'line.dat' using 1:2 with lines title 'y = 2t'\n";
  return f;
}

TEST(ReportsPage, Base64MatchesRfc4648) {
  EXPECT_EQ(base64Encode(""), "");
  EXPECT_EQ(base64Encode("f"), "Zg==");
  EXPECT_EQ(base64Encode("fo"), "Zm8=");
  EXPECT_EQ(base64Encode("foo"), "Zm9v");
  EXPECT_EQ(base64Encode("foob"), "Zm9vYg==");
  EXPECT_EQ(base64Encode("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64Encode("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64Encode(std::string("\xff\xfe\x00", 3)), "//4A");
}

TEST(ReportsPage, EscapesTextAndQuotesGnuplotStrings) {
  EXPECT_EQ(htmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  EXPECT_EQ(gnuplotQuote("it's"), "'it''s'");
  EXPECT_EQ(formatNumber(0.000123456, 3), "0.000123");
  EXPECT_EQ(formatNumber(NAN), "–");
}

TEST(ReportsPage, GnuplotRendersSvgAndPngOfTheAskedSize) {
  const std::string dir = scratch("render");
  std::vector<RenderedFigure> figures{writeFigure(dir, lineFigure())};
  EXPECT_TRUE(std::filesystem::exists(dir + "/line.gp"));
  EXPECT_EQ(readFile(dir + "/line.dat"), "# t y\n0 0\n1 2\n2 4\n");
  renderFigures(figures);
  ASSERT_TRUE(figures[0].rendered) << figures[0].error;
  const std::string svg = readFile(dir + "/line.svg");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // PNG: signature, then the IHDR chunk with width and height as big-endian 32-bit numbers.
  const std::string png = readFile(dir + "/line.png");
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  auto be32 = [&](size_t at) {
    return (unsigned(uint8_t(png[at])) << 24) | (unsigned(uint8_t(png[at + 1])) << 16) |
           (unsigned(uint8_t(png[at + 2])) << 8) | unsigned(uint8_t(png[at + 3]));
  };
  EXPECT_EQ(be32(16), 640u);
  EXPECT_EQ(be32(20), 400u);
  // The script alone re-renders: what a user who restyles it runs.
  std::filesystem::remove(dir + "/line.svg");
  const std::string command = "cd '" + dir + "' && gnuplot line.gp 2>/dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/line.svg"));
}

TEST(ReportsPage, MissingGnuplotLeavesDataAndScriptAndSaysWhy) {
  const std::string dir = scratch("missing");
  std::vector<RenderedFigure> figures{writeFigure(dir, lineFigure())};
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  setenv("PATH", dir.c_str(), 1);  // no gnuplot here
  renderFigures(figures);
  setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(figures[0].rendered);
  EXPECT_NE(figures[0].error.find("gnuplot is not installed"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir + "/line.dat"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/line.gp"));
  ReportPage page("t");
  page.figure(figures[0]);
  EXPECT_NE(page.html().find("Figure not rendered"), std::string::npos);
}

TEST(ReportsPage, HtmlIsSelfContainedAndMarkdownLinksTheSvg) {
  const std::string dir = scratch("page");
  std::vector<RenderedFigure> figures{writeFigure(dir, lineFigure())};
  renderFigures(figures);
  ASSERT_TRUE(figures[0].rendered) << figures[0].error;
  ReportPage page("A <report>");
  page.heading("Numbers");
  page.table({"a", "b|c"}, {{"1", "2"}});
  page.figure(figures[0]);
  const std::string html = page.html();
  EXPECT_NE(html.find("<title>A &lt;report&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64," + base64Encode(readFile(dir + "/line.png"))), std::string::npos);
  EXPECT_EQ(html.find("src=\"line"), std::string::npos);  // nothing loaded from beside the page
  EXPECT_EQ(html.find("http"), std::string::npos);
  const std::string md = page.markdown();
  // Markdown passes inline HTML through: user text is escaped there too (issue 15).
  EXPECT_NE(md.find("# A &lt;report&gt;"), std::string::npos);
  EXPECT_EQ(md.find("<report>"), std::string::npos);
  EXPECT_NE(md.find("| a | b\\|c |"), std::string::npos);
  EXPECT_NE(md.find("![a straight line](line.svg)"), std::string::npos);
}

TEST(ReportsPage, UserTextCannotBreakAMarkdownTableOrFence) {
  ReportPage page("arm");
  page.table({"key", "value"}, {{"name", "two\nlines | <b>"}});
  page.code("a ``` inside");
  const std::string md = page.markdown();
  EXPECT_NE(md.find("| name | two lines \\| &lt;b&gt; |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("````\na ``` inside\n````"), std::string::npos) << md;  // a longer fence
}

// Markdown has syntax of its own besides inline HTML (issue 25): a name that is a link, an image,
// emphasis, code or a heading shows as typed, not as what it spells.
TEST(ReportsPage, UserTextMakesNoLinkImageEmphasisOrHeadingInMarkdown) {
  const std::string name = "[x](javascript:alert(1)) ![i](http://e/t.png) __init__ *b* `c` ~~s~~ #h <b>";
  ReportPage page(name);
  page.heading(name);
  page.paragraph(name);
  page.paragraph("1. not a list\n# nor a heading\n    nor code");
  page.paragraph("- nor an item");
  page.table({"key", "value"}, {{"name", name}});
  const std::string md = page.markdown();
  const std::string escaped =
      "[x\\](javascript:alert(1)) ![i\\](http://e/t.png) \\_\\_init\\_\\_ \\*b\\* \\`c\\` \\~\\~s\\~\\~ \\#h &lt;b&gt;";
  EXPECT_NE(md.find("# " + escaped + "\n"), std::string::npos) << md;      // the title
  EXPECT_NE(md.find("## " + escaped + "\n"), std::string::npos) << md;     // a heading
  EXPECT_NE(md.find("\n\\" + escaped + "\n"), std::string::npos) << md;  // a paragraph: no "[x]: url" either
  EXPECT_NE(md.find("| name | " + escaped + " |"), std::string::npos) << md;
  for (std::size_t at = md.find("]("); at != std::string::npos; at = md.find("](", at + 1))
    EXPECT_EQ(md[at - 1], '\\') << "a link or an image at " << at << ": " << md;
  // The page's own text stays plain where nothing can act: "t [s]", "q_d".
  page.paragraph("t [s], q_d, ρ_local");
  EXPECT_NE(page.markdown().find("\nt [s], q_d, ρ_local\n"), std::string::npos) << page.markdown();
  EXPECT_NE(md.find("\n1\\. not a list \\# nor a heading     nor code\n"), std::string::npos) << md;
  EXPECT_NE(md.find("\n\\- nor an item\n"), std::string::npos) << md;
}

}  // namespace
}  // namespace ejtune
