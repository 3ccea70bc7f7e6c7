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

// Why a check before TinyXML at all: TinyXML 2.6.2 steps over as many bytes as a UTF-8 lead byte
// announces (TiXmlBase::GetChar), past the terminating NUL when the text ends inside the
// sequence, and reads on from there (urdf_fuzzer: a heap-buffer-overflow in TiXmlBase::ReadName
// on a file ending in "\xe2 "). Malformed UTF-8 elsewhere makes it swallow markup. Refusing
// every ill-formed sequence is simpler to trust than refusing only the dangerous ones.
// Well-formed UTF-8 per the Unicode standard, table 3-7: the second byte's range depends on the
// lead byte (that excludes overlong forms, surrogates and code points past U+10FFFF).
Utf8Problem findBadUtf8(const std::string& text) {
  const std::size_t n = text.size();
  std::size_t line_start = 0;
  int line = 1;
  for (std::size_t i = 0; i < n;) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      if (b == '\n') ++line, line_start = i + 1;
      ++i;
      continue;
    }
    int length = 0;                        // bytes in the sequence b starts
    unsigned char low = 0x80, high = 0xBF;  // the allowed range of its second byte
    const char* why = nullptr;
    if (b >= 0xC2 && b <= 0xDF) length = 2;
    else if (b >= 0xE0 && b <= 0xEF) length = 3, low = b == 0xE0 ? 0xA0 : 0x80, high = b == 0xED ? 0x9F : 0xBF;
    else if (b >= 0xF0 && b <= 0xF4) length = 4, low = b == 0xF0 ? 0x90 : 0x80, high = b == 0xF4 ? 0x8F : 0xBF;
    else if (b <= 0xBF) why = "a continuation byte without a lead byte";
    else why = "a byte that is never in UTF-8";  // 0xC0, 0xC1 (overlong only), 0xF5-0xFF
    for (int k = 1; !why && k < length; ++k) {
      if (i + k >= n) {
        why = "a sequence cut short by the end of the file";
        break;
      }
      const auto c = static_cast<unsigned char>(text[i + k]);
      const unsigned char lo = k == 1 ? low : 0x80, hi = k == 1 ? high : 0xBF;
      if (c < lo || c > hi)
        why = c < 0x80 || c > 0xBF ? "a sequence cut short"
              : b == 0xE0 || b == 0xF0 ? "an overlong form"
              : b == 0xED              ? "a surrogate"
                                       : "a code point past U+10FFFF";
    }
    if (why) {
      Utf8Problem p;
      p.found = true;
      p.offset = i;
      p.line = line;
      p.column = static_cast<int>(i - line_start) + 1;
      p.byte = b;
      p.why = why;
      return p;
    }
    i += static_cast<std::size_t>(length);
  }
  return {};
}

}  // namespace ejtune
