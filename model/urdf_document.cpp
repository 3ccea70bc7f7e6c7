// parseUrdf through the urdfdom plug-in (model/urdfdom/urdf_plugin.cpp).
#include "model/urdf_document.hpp"

#include "model/plugin.hpp"

#ifndef EJTUNE_URDF_PLUGIN_BUILD_PATH
#define EJTUNE_URDF_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {

UrdfDocument parseUrdf(const std::string& text) {
  static const PluginSpec spec{"libejtune_urdfdom.so", "EJTUNE_URDF_PLUGIN", EJTUNE_URDF_PLUGIN_BUILD_PATH,
                               "ejtune_parse_urdf", kUrdfPluginVersion, "reading URDF arms"};
  const auto parse = reinterpret_cast<UrdfPluginParse>(pluginEntry(spec));
  UrdfDocument doc;
  parse(text, doc);
  return doc;
}

}  // namespace ejtune
