#include "model/xml_shape.hpp"

namespace ejtune {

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
      // A start tag: find its end, outside quoted attribute values.
      std::size_t k = i + 1;
      char quote = 0;
      for (; k < n; ++k) {
        const char d = text[k];
        if (d == '\n') ++line;
        if (quote) {
          if (d == quote) quote = 0;
        } else if (d == '"' || d == '\'') {
          quote = d;
        } else if (d == '>') {
          break;
        }
      }
      const bool self_closing = k < n && k > i + 1 && text[k - 1] == '/';
      ++shape.elements;
      if (shape.elements > element_limit && shape.count_line == 0) shape.count_line = line;
      if (!self_closing) {
        ++depth;
        if (depth > shape.max_depth) {
          shape.max_depth = depth;
          shape.deepest_line = line;
        }
      }
      i = k + 1;
    }
  }
  return shape;
}

}  // namespace ejtune
