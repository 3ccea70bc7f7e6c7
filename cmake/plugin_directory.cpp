// Compiled into each downstream target that links ejtune::ejtune (ejtuneConfig.cmake): tells
// ejtune where its plug-ins were installed, since the downstream executable is not beside them.
#include "model/plugin.hpp"

namespace {
const bool ejtune_plugin_directory_added = (ejtune::addPluginDirectory(EJTUNE_INSTALLED_PLUGIN_DIR), true);
}  // namespace
