#include "reports/report_page.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "model/input_error.hpp"
#include "model/output_file.hpp"

namespace ejtune {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kStyle =
    "body{font-family:Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
    "color:#222;line-height:1.45}"
    "h1{font-size:1.7em;border-bottom:2px solid #0072B2;padding-bottom:.2em}"
    "h2{font-size:1.3em;margin-top:1.6em;border-bottom:1px solid #ccc}"
    "h3{font-size:1.1em}"
    "table{border-collapse:collapse;margin:1em 0;font-size:.92em}"
    "th,td{border:1px solid #bbb;padding:.3em .6em;text-align:left;vertical-align:top}"
    "th{background:#eef3f8}"
    "figure{margin:1.2em 0;page-break-inside:avoid}"
    "figure img{max-width:100%;border:1px solid #ddd}"
    "figcaption{font-size:.9em;color:#444}"
    "pre{background:#f6f6f6;padding:.6em;overflow-x:auto;font-size:.88em}"
    ".missing{border:1px dashed #c00;color:#c00;padding:1em}";

}  // namespace

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Markdown renders inline HTML, and its own syntax makes links, images, emphasis and code: in user
// text (an arm name, a path) '<', '>', '&' and '"' are HTML entities, as on the HTML page, and what
// would start Markdown's inline syntax is backslash-escaped, so that "[x](javascript:..)" or
// "__init__" shows as typed. Only what can act is escaped, so that the page's own text stays
// readable as plain text: a ']' before '(' or '[' (no link or image can close), '_' not between
// letters ("q_d" is no emphasis), and \ ` * # | ~ everywhere. A newline becomes a space (a
// paragraph renders one as a space anyway; on a line of its own the text could start a heading).
std::string markdownLine(const std::string& text) {
  const std::string html = htmlEscape(text);
  const auto letter = [&](std::size_t k) {  // UTF-8 bytes of letters count as letters
    return k < html.size() && (std::isalnum(static_cast<unsigned char>(html[k])) || (html[k] & 0x80));
  };
  std::string out;
  for (std::size_t k = 0; k < html.size(); ++k) {
    const char c = html[k];
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    const bool acts = std::string_view("\\`*#|~").find(c) != std::string_view::npos ||
                      (c == '_' && !(k > 0 && letter(k - 1) && letter(k + 1))) ||
                      (c == ']' && k + 1 < html.size() && (html[k + 1] == '(' || html[k + 1] == '['));
    if (acts) out += '\\';
    out += c;
  }
  return out;
}

std::string markdownText(const std::string& text) {
  // Where a paragraph starts, "- ", "+ ", "= ", "1. ", "[x]: url" or four spaces would make a
  // list, a heading's underline, a link definition or code of it.
  std::string out = markdownLine(text);
  out.erase(0, std::min(out.find_first_not_of(' '), out.size()));
  std::size_t digits = 0;
  while (digits < out.size() && std::isdigit(static_cast<unsigned char>(out[digits]))) ++digits;
  if (digits > 0 && digits < out.size() && (out[digits] == '.' || out[digits] == ')')) out.insert(digits, "\\");
  else if (!out.empty() && std::string_view("-+=[").find(out[0]) != std::string_view::npos) out.insert(0, "\\");
  return out;
}

std::string markdownLabel(const std::string& text) { return markdownLine(text); }

std::string base64Encode(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t k = 0;
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) |
                       (static_cast<unsigned char>(bytes[k + 1]) << 8) | static_cast<unsigned char>(bytes[k + 2]);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += table[v & 63];
  }
  const size_t rest = bytes.size() - k;
  if (rest == 1) {
    const unsigned v = static_cast<unsigned char>(bytes[k]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (rest == 2) {
    const unsigned v = (static_cast<unsigned char>(bytes[k]) << 16) | (static_cast<unsigned char>(bytes[k + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

ReportPage::ReportPage(std::string title) : title_(std::move(title)) {
  markdown_ = "# " + markdownLine(title_) + "\n\n";
}

void ReportPage::heading(const std::string& text, int level) {
  level = std::clamp(level, 2, 4);
  html_body_ += "<h" + std::to_string(level) + ">" + htmlEscape(text) + "</h" + std::to_string(level) + ">\n";
  if (!html_only_) markdown_ += std::string(level, '#') + " " + markdownLine(text) + "\n\n";
}

void ReportPage::paragraph(const std::string& text) {
  html_body_ += "<p>" + htmlEscape(text) + "</p>\n";
  if (!html_only_) markdown_ += markdownText(text) + "\n\n";
}

void ReportPage::code(const std::string& text) {
  html_body_ += "<pre>" + htmlEscape(text) + "</pre>\n";
  if (!html_only_) {
    // A fence longer than any run of backticks in the text, so the text cannot close it.
    std::string fence = "```";
    while (text.find(fence) != std::string::npos) fence += '`';
    markdown_ += fence + "\n" + text + "\n" + fence + "\n\n";
  }
}

void ReportPage::table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
  html_body_ += "<table>\n<tr>";
  for (const auto& h : header) html_body_ += "<th>" + htmlEscape(h) + "</th>";
  html_body_ += "</tr>\n";
  for (const auto& row : rows) {
    html_body_ += "<tr>";
    for (const auto& cell : row) html_body_ += "<td>" + htmlEscape(cell) + "</td>";
    html_body_ += "</tr>\n";
  }
  html_body_ += "</table>\n";
  if (html_only_) return;
  const auto cell = [](const std::string& text) { return markdownLine(text); };  // '|' escaped there
  markdown_ += "|";
  for (const auto& h : header) markdown_ += " " + cell(h) + " |";
  markdown_ += "\n|";
  for (size_t k = 0; k < header.size(); ++k) markdown_ += "---|";
  markdown_ += "\n";
  for (const auto& row : rows) {
    markdown_ += "|";
    for (const auto& c : row) markdown_ += " " + cell(c) + " |";
    markdown_ += "\n";
  }
  markdown_ += "\n";
}

void ReportPage::figure(const RenderedFigure& figure, const std::string& link_prefix) {
  const std::string png_path = figure.directory + "/" + figure.png;
  html_body_ += "<figure id=\"" + htmlEscape(figure.name) + "\">\n";
  if (figure.rendered) {
    html_body_ += "<img alt=\"" + htmlEscape(figure.caption) + "\" src=\"data:image/png;base64," +
                  base64Encode(readFile(png_path)) + "\">\n";
  } else {
    html_body_ += "<div class=\"missing\">Figure not rendered: " + htmlEscape(figure.error) + "</div>\n";
  }
  html_body_ += "<figcaption>" + htmlEscape(figure.caption) + " <small>(files: " +
                htmlEscape(link_prefix + figure.script) + ", " + htmlEscape(link_prefix + figure.svg);
  for (const auto& d : figure.data) html_body_ += ", " + htmlEscape(link_prefix + d);
  html_body_ += ")</small></figcaption>\n</figure>\n";
  if (html_only_) return;
  if (figure.rendered)
    markdown_ += "![" + markdownLabel(figure.caption) + "](" + link_prefix + figure.svg + ")\n\n";
  else
    markdown_ += "*Figure " + markdownLine(figure.name) + " not rendered: " + markdownLine(figure.error) + "*\n\n";
}

std::string ReportPage::html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + htmlEscape(title_) +
         "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" + htmlEscape(title_) + "</h1>\n" +
         html_body_ + "</body>\n</html>\n";
}

std::string ReportPage::markdown() const { return markdown_; }

void ReportPage::write(const std::string& html_path, const std::string& markdown_path) const {
  if (!html_path.empty()) writeFileAtomically(html_path, html());
  if (!markdown_path.empty()) writeFileAtomically(markdown_path, markdown());
}

}  // namespace ejtune
