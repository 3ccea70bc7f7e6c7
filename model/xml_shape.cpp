#include "model/xml_shape.hpp"

namespace ejtune {
namespace {

// A start tag from text[i] = '<': the index of its '>' (or the end of the text) outside quoted
// attribute values, its attributes (each a '=' outside quotes), the newlines it spans counted.
struct StartTag {
  std::size_t end = 0;
  long attributes = 0;
};

StartTag scanStartTag(const std::string& text, std::size_t i, int& line) {
  StartTag tag;
  std::size_t k = i + 1;
  char quote = 0;
  for (; k < text.size(); ++k) {
    const char d = text[k];
    if (d == '\n') ++line;
    if (quote) {
      if (d == quote) quote = 0;
    } else if (d == '"' || d == '\'') {
      quote = d;
    } else if (d == '=') {
      ++tag.attributes;
    } else if (d == '>') {
      break;
    }
  }
  tag.end = k;
  return tag;
}

}  // namespace

XmlShape measureXml(const std::string& text, long element_limit) {
  XmlShape shape;
  int depth = 0, line = 1;
  const std::size_t n = text.size();
  auto skipTo = [&](std::size_t from, const char* end) {  // index just past `end`, counting lines
    const std::size_t at = text.find(end, from);
    const std::size_t stop = at == std::string::npos ? n : at + std::char_traits<char>::length(end);
    for (std::size_t k = from; k < stop; ++k) line += text[k] == '\n';
    return stop;
  };
  std::size_t i = 0;
  while (i < n) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (c != '<') {
      ++i;
      continue;
    }
    if (text.compare(i, 4, "<!--") == 0) i = skipTo(i + 4, "-->");
    else if (text.compare(i, 9, "<![CDATA[") == 0) i = skipTo(i + 9, "]]>");
    else if (i + 1 < n && (text[i + 1] == '?' || text[i + 1] == '!')) i = skipTo(i + 2, ">");
    else if (i + 1 < n && text[i + 1] == '/') {
      if (depth > 0) --depth;
      i = skipTo(i + 2, ">");
    } else {
      const int start_line = line;
      const StartTag tag = scanStartTag(text, i, line);
      if (tag.attributes > shape.max_attributes) {
        shape.max_attributes = tag.attributes;
        shape.widest_line = start_line;
      }
      const bool self_closing = tag.end < n && tag.end > i + 1 && text[tag.end - 1] == '/';
      ++shape.elements;
      if (shape.elements > element_limit && shape.count_line == 0) shape.count_line = line;
      if (!self_closing && ++depth > shape.max_depth) {
        shape.max_depth = depth;
        shape.deepest_line = line;
      }
      i = tag.end + 1;
    }
  }
  return shape;
}

}  // namespace ejtune
