// Optional heavy libraries behind a dlopen boundary (Ipopt for `tune`, urdfdom for `kind: urdf`
// arms). Linked into ejtune they cost every process their loading and relocation, about 4 ms
// and 0.5 ms of a ~10-ms `simulate` (issue 2); as plug-ins they load only when used. A plug-in
// exports `<entry>` and `<entry>_version`. ejtune links its C++ runtime statically while a
// plug-in uses the shared one, so the boundary carries only plain data (strings and vectors:
// both runtimes allocate with the same malloc) and virtual calls, and no exception crosses it
// in either direction: entry points catch everything, and so do the callbacks they call.
#pragma once

#include <string>
#include <vector>

namespace ejtune {

struct PluginSpec {
  const char* file;         ///< e.g. "libejtune_ipopt.so"
  const char* env;          ///< environment variable that may name the file's full path
  const char* build_path;   ///< where the build tree put it ("" if unknown)
  const char* entry;        ///< the exported function
  int version;              ///< what `<entry>_version()` must return
  const char* purpose;      ///< for the error message, e.g. "stage 1 of tune"
};

/// The address of spec.entry, loading the plug-in on first use (thread-safe). Search order:
///   $env (the file itself), then in the directory $EJTUNE_PLUGIN_DIR,
///   the directories given to addPluginDirectory (the Python module and an installed package's
///   downstream executables add the prefix's lib/ejtune, wherever the prefix went),
///   next to the running executable, ../lib/ejtune/ and ../<libdir>/ejtune/ beside it,
///   <libdir>/ejtune of the configured install prefix, the build tree.
/// Throws std::runtime_error naming every place it looked.
void* pluginEntry(const PluginSpec& spec);

/// Adds a directory to look for plug-ins in, before the executable's (thread-safe, idempotent).
/// For code that knows where its package was installed while the executable does not (a Python
/// interpreter, a downstream program).
void addPluginDirectory(const std::string& directory);

/// The file each plug-in loaded so far came from, in load order (for diagnostics and tests).
std::vector<std::string> loadedPluginFiles();

}  // namespace ejtune
