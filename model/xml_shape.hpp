// The shape of an XML text (nesting depth, element count), measured by a flat scan without
// recursion, so that a hostile URDF is refused before the recursive XML reader under urdfdom
// (TinyXML) sees it: 50 000 nested elements overflow its stack, 200 000 links exhaust time, and
// 100 000 attributes on one element take minutes (TinyXML looks each new attribute up among the
// element's others, one by one: quadratic in the attributes of an element).
#pragma once

#include <cstddef>
#include <string>

namespace ejtune {

struct XmlShape {
  int max_depth = 0;      ///< deepest element nesting
  long elements = 0;      ///< element start tags
  int deepest_line = 0;   ///< 1-based line where max_depth was first reached
  int count_line = 0;     ///< 1-based line of the element that passed `element_limit` (0: none)
  long max_attributes = 0;  ///< the most attributes on one element
  int widest_line = 0;      ///< 1-based line of the first element with max_attributes
};

/// Scans `text`: comments, CDATA, processing instructions and declarations are skipped,
/// `<a/>` opens and closes. Stops counting past `element_limit` elements (the line is kept).
XmlShape measureXml(const std::string& text, long element_limit);

/// Where `text` stops being well-formed UTF-8 (the Unicode standard's table 3-7: no overlong
/// forms, no surrogates, nothing past U+10FFFF, no truncated sequence, never 0xC0, 0xC1 or
/// 0xF5-0xFF). TinyXML 2.6.2 (Debian's, under urdfdom) reads past the end of its buffer on
/// malformed UTF-8 (a heap overflow in TiXmlBase::ReadName, found by urdf_fuzzer), so a URDF is
/// checked before it sees it.
struct Utf8Problem {
  bool found = false;     ///< false: the text is well-formed UTF-8
  std::size_t offset = 0; ///< 0-based offset of the first byte of the ill-formed sequence
  int line = 0;           ///< its 1-based line
  int column = 0;         ///< its 1-based column, in bytes from the start of the line
  unsigned char byte = 0; ///< that byte
  const char* why = "";   ///< e.g. "a truncated sequence"
};

/// One pass over `text`, linear in its size.
Utf8Problem findBadUtf8(const std::string& text);

}  // namespace ejtune
