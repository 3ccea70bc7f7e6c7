// A report as a page: headings, paragraphs, tables and figures, written two ways —
// a self-contained HTML file (styles inline, every figure embedded as a base64 PNG, so it opens
// with no network and no other file) and a short Markdown file that links the figures' SVGs.
#pragma once

#include <string>
#include <vector>

#include "reports/figure.hpp"

#include "model/text_format.hpp"  // formatNumber

namespace ejtune {

class ReportPage {
 public:
  explicit ReportPage(std::string title);

  void heading(const std::string& text, int level = 2);
  void paragraph(const std::string& text);
  /// Monospaced text kept as is (e.g. the command that made the report).
  void code(const std::string& text);
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);
  /// A figure; in the HTML its PNG is embedded, in Markdown its SVG linked. `link_prefix` is the
  /// path from the page's directory to the figure's directory ("" when they are the same).
  void figure(const RenderedFigure& figure, const std::string& link_prefix = "");
  /// Only in the HTML page (e.g. the figure gallery's detail); Markdown stays short.
  void htmlOnly(bool on) { html_only_ = on; }

  std::string html() const;
  std::string markdown() const;
  /// Writes html() to html_path and markdown() to markdown_path (either may be empty).
  void write(const std::string& html_path, const std::string& markdown_path) const;

 private:
  std::string title_;
  std::string html_body_, markdown_;
  bool html_only_ = false;
};

std::string htmlEscape(const std::string& text);
/// User text on one line of Markdown (headings, table cells): HTML-escaped as on the HTML page
/// (Markdown passes inline HTML through), what would start Markdown's inline syntax (a link, an
/// image, emphasis, code) backslash-escaped, newlines made spaces. It then reads as typed.
std::string markdownLine(const std::string& text);
/// The same as a paragraph: nor does its start make a list, a heading or code.
std::string markdownText(const std::string& text);
/// The same inside [ ] (an image's alt text).
std::string markdownLabel(const std::string& text);
std::string base64Encode(const std::string& bytes);

}  // namespace ejtune
