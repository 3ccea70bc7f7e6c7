#include "model/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <vector>

// Where `cmake --install` puts the plug-ins, from the prefix configured at build time
// (CMakeLists.txt); an install elsewhere (--prefix P) is found through addPluginDirectory.
#ifndef EJTUNE_PLUGIN_INSTALL_DIR
#define EJTUNE_PLUGIN_INSTALL_DIR ""
#endif
#ifndef EJTUNE_PLUGIN_LIBDIR
#define EJTUNE_PLUGIN_LIBDIR "lib"
#endif

namespace ejtune {

namespace {

// Construct-on-first-use: addPluginDirectory may run from another file's static initializer.
std::mutex& registryMutex() {
  static std::mutex mutex;
  return mutex;
}
std::vector<std::string>& addedDirectories() {
  static std::vector<std::string> directories;
  return directories;
}
std::vector<std::string>& loadedFiles() {
  static std::vector<std::string> files;
  return files;
}

std::vector<std::filesystem::path> candidates(const PluginSpec& spec) {
  namespace fs = std::filesystem;
  std::vector<fs::path> paths;
  if (const char* env = std::getenv(spec.env); env != nullptr && *env != '\0') paths.emplace_back(env);
  if (const char* dir = std::getenv("EJTUNE_PLUGIN_DIR"); dir != nullptr && *dir != '\0')
    paths.push_back(fs::path(dir) / spec.file);
  for (const auto& dir : addedDirectories()) paths.push_back(fs::path(dir) / spec.file);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(exe.parent_path() / spec.file);
    paths.push_back(exe.parent_path().parent_path() / "lib" / "ejtune" / spec.file);
    if (std::string(EJTUNE_PLUGIN_LIBDIR) != "lib")
      paths.push_back(exe.parent_path().parent_path() / EJTUNE_PLUGIN_LIBDIR / "ejtune" / spec.file);
  }
  if (*EJTUNE_PLUGIN_INSTALL_DIR != '\0') paths.push_back(fs::path(EJTUNE_PLUGIN_INSTALL_DIR) / spec.file);
  if (*spec.build_path != '\0') paths.emplace_back(spec.build_path);
  return paths;
}

void* load(const PluginSpec& spec) {
  const std::string version_symbol = std::string(spec.entry) + "_version";
  std::string tried;
  for (const auto& path : candidates(spec)) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path.string() + " (missing)";
      continue;
    }
    // RTLD_NODELETE: the module stays mapped, so its statics outlive every caller.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
      tried += "\n  " + path.string() + " (" + dlerror() + ")";
      continue;
    }
    auto version = reinterpret_cast<int (*)()>(dlsym(handle, version_symbol.c_str()));
    void* entry = dlsym(handle, spec.entry);
    if (version == nullptr || entry == nullptr || version() != spec.version) {
      tried += "\n  " + path.string() + " (not this version's plug-in)";
      dlclose(handle);
      continue;
    }
    loadedFiles().push_back(path.string());
    return entry;
  }
  throw std::runtime_error("cannot load the plug-in " + std::string(spec.file) + " (" + spec.purpose +
                           "); looked at:" + tried + "\nset " + spec.env +
                           " to its path, or rebuild (ninja -C build)");
}

}  // namespace

void* pluginEntry(const PluginSpec& spec) {
  static std::map<std::string, void*> loaded;  // a failure is not kept: it is retried, and says why again
  const std::string key = std::string(spec.file) + ":" + spec.entry + ":" + std::to_string(spec.version);
  const std::lock_guard<std::mutex> lock(registryMutex());
  auto it = loaded.find(key);
  if (it != loaded.end()) return it->second;
  void* entry = load(spec);
  loaded.emplace(key, entry);
  return entry;
}

void addPluginDirectory(const std::string& directory) {
  const std::lock_guard<std::mutex> lock(registryMutex());
  auto& directories = addedDirectories();
  if (std::find(directories.begin(), directories.end(), directory) == directories.end())
    directories.push_back(directory);
}

std::vector<std::string> loadedPluginFiles() {
  const std::lock_guard<std::mutex> lock(registryMutex());
  return loadedFiles();
}

}  // namespace ejtune
