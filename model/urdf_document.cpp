// parseUrdf through the urdfdom plug-in (model/urdfdom/urdf_plugin.cpp).
#include "model/urdf_document.hpp"

#include "model/plugin.hpp"
#include "model/xml_shape.hpp"

#ifndef EJTUNE_URDF_PLUGIN_BUILD_PATH
#define EJTUNE_URDF_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {

UrdfDocument parseUrdf(const std::string& text) {
  // Refused before the recursive XML reader sees them (model/xml_shape.hpp). A real robot's URDF
  // nests about 5 deep (robot > link > visual > geometry > mesh) and has at most a few thousand
  // elements; the limits leave a wide margin.
  const XmlShape shape = measureXml(text, kUrdfMaxElements);
  if (shape.max_depth > kUrdfMaxDepth || shape.count_line > 0) {
    UrdfDocument doc;
    doc.valid = false;
    doc.xml_error = true;
    doc.error_line = shape.max_depth > kUrdfMaxDepth ? shape.deepest_line : static_cast<int>(shape.count_line);
    doc.messages = shape.max_depth > kUrdfMaxDepth
                       ? "line " + std::to_string(shape.deepest_line) + ": XML elements nested deeper than " +
                             std::to_string(kUrdfMaxDepth) + " (a URDF needs about 5)"
                       : "line " + std::to_string(shape.count_line) + ": more than " +
                             std::to_string(kUrdfMaxElements) + " XML elements";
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
