// The shape of an XML text (nesting depth, element count), measured by a flat scan without
// recursion, so that a hostile URDF is refused before the recursive XML reader under urdfdom
// (TinyXML) sees it: 50 000 nested elements overflow its stack, 200 000 links exhaust time.
#pragma once

#include <string>

namespace ejtune {

struct XmlShape {
  int max_depth = 0;      ///< deepest element nesting
  long elements = 0;      ///< element start tags
  int deepest_line = 0;   ///< 1-based line where max_depth was first reached
  int count_line = 0;     ///< 1-based line of the element that passed `element_limit` (0: none)
};

/// Scans `text`: comments, CDATA, processing instructions and declarations are skipped,
/// `<a/>` opens and closes. Stops counting past `element_limit` elements (the line is kept).
XmlShape measureXml(const std::string& text, long element_limit);

}  // namespace ejtune
