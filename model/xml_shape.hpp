// The shape of an XML text (nesting depth, element count), measured by a flat scan without
// recursion, so that a hostile URDF is refused before the recursive XML reader under urdfdom
// (TinyXML) sees it: 50 000 nested elements overflow its stack, 200 000 links exhaust time, and
// 100 000 attributes on one element take minutes (TinyXML looks each new attribute up among the
// element's others, one by one: quadratic in the attributes of an element).
#pragma once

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

}  // namespace ejtune
