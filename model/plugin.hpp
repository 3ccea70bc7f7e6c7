// Optional heavy libraries behind a dlopen boundary (Ipopt for `tune`, urdfdom for `kind: urdf`
// arms). Linked into ejtune they cost every process their loading and relocation, about 4 ms
// and 0.5 ms of a ~10-ms `simulate` (issue 2); as plug-ins they load only when used. A plug-in
// exports `<entry>` and `<entry>_version`. ejtune links its C++ runtime statically while a
// plug-in uses the shared one, so the boundary carries only plain data (strings and vectors:
// both runtimes allocate with the same malloc) and virtual calls, and no exception crosses it
// in either direction: entry points catch everything, and so do the callbacks they call.
#pragma once

#include <string>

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
/// $env, next to the running executable, ../lib/ejtune/ beside it, the build tree. Throws
/// std::runtime_error naming every place it looked.
void* pluginEntry(const PluginSpec& spec);

}  // namespace ejtune
