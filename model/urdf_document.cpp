// parseUrdf through the urdfdom plug-in (model/urdfdom/urdf_plugin.cpp).
#include "model/urdf_document.hpp"

#include <utility>

#include "model/plugin.hpp"
#include "model/xml_shape.hpp"

#ifndef EJTUNE_URDF_PLUGIN_BUILD_PATH
#define EJTUNE_URDF_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {

namespace {

// The first of the limits in urdf_document.hpp that `shape` passes: its line and the message ("" if none).
std::pair<int, std::string> shapeProblem(const XmlShape& shape) {
  const auto at = [](int line) { return "line " + std::to_string(line) + ": "; };
  if (shape.max_depth > kUrdfMaxDepth)
    return {shape.deepest_line, at(shape.deepest_line) + "XML elements nested deeper than " +
                                    std::to_string(kUrdfMaxDepth) + " (a URDF needs about 5)"};
  if (shape.count_line > 0)
    return {shape.count_line, at(shape.count_line) + "more than " + std::to_string(kUrdfMaxElements) + " XML elements"};
  if (shape.max_attributes > kUrdfMaxAttributes)
    return {shape.widest_line, at(shape.widest_line) + "an element with " + std::to_string(shape.max_attributes) +
                                   " attributes, more than " + std::to_string(kUrdfMaxAttributes) +
                                   " (a URDF element has at most 6)"};
  return {0, ""};
}

// "byte 0xff at column 7 (a byte that is never in UTF-8)" for the first ill-formed byte of `text`.
std::string utf8Message(const Utf8Problem& p) {
  static const char* hex = "0123456789abcdef";
  return "line " + std::to_string(p.line) + ": not UTF-8 text: byte 0x" + hex[p.byte >> 4] + hex[p.byte & 15] +
         " at column " + std::to_string(p.column) + " (" + p.why + ")";
}

}  // namespace

UrdfDocument parseUrdf(const std::string& text) {
  // Malformed UTF-8 first: TinyXML 2.6.2 overreads its buffer on it (findBadUtf8 in
  // model/xml_shape.hpp, found by urdf_fuzzer). Linear in the text, as the shape below.
  if (const Utf8Problem bad = findBadUtf8(text); bad.found) {
    UrdfDocument doc;
    doc.valid = false;
    doc.xml_error = true;
    doc.error_line = bad.line;
    doc.messages = utf8Message(bad);
    return doc;
  }
  // Refused before the XML reader under urdfdom sees them (model/xml_shape.hpp): it recurses
  // into the nesting and is quadratic in an element's attributes. A real robot's URDF nests about
  // 5 deep (robot > link > visual > geometry > mesh), has at most a few thousand elements and 6
  // attributes on one (<inertia>); the limits leave a wide margin.
  const auto [line, problem] = shapeProblem(measureXml(text, kUrdfMaxElements));
  if (!problem.empty()) {
    UrdfDocument doc;
    doc.valid = false;
    doc.xml_error = true;
    doc.error_line = line;
    doc.messages = problem;
    return doc;
  }
  static const PluginSpec spec{"libejtune_urdfdom.so", "EJTUNE_URDF_PLUGIN", EJTUNE_URDF_PLUGIN_BUILD_PATH,
                               "ejtune_parse_urdf", kUrdfPluginVersion, "reading URDF arms"};
  const auto parse = reinterpret_cast<UrdfPluginParse>(pluginEntry(spec));
  UrdfDocument doc;
  parse(text, doc);
  return doc;
}

}  // namespace ejtune
