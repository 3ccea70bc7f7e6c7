// Loads the Ipopt plug-in (tuner/ipopt/ipopt_plugin.cpp) on the first solve; see dense_nlp.hpp.
// Search order: $EJTUNE_IPOPT_PLUGIN (a file), next to the running executable, ../lib/ejtune/
// beside it (an installed tree), then the build tree that produced this library.
#include <dlfcn.h>

#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "tuner/dense_nlp.hpp"

#ifndef EJTUNE_IPOPT_PLUGIN_BUILD_PATH
#define EJTUNE_IPOPT_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {

namespace {

constexpr const char* kPluginFile = "libejtune_ipopt.so";

std::vector<std::filesystem::path> candidates() {
  namespace fs = std::filesystem;
  std::vector<fs::path> paths;
  if (const char* env = std::getenv("EJTUNE_IPOPT_PLUGIN"); env != nullptr && *env != '\0') paths.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back(exe.parent_path() / kPluginFile);
    paths.push_back(exe.parent_path().parent_path() / "lib" / "ejtune" / kPluginFile);
  }
  if (*EJTUNE_IPOPT_PLUGIN_BUILD_PATH != '\0') paths.emplace_back(EJTUNE_IPOPT_PLUGIN_BUILD_PATH);
  return paths;
}

IpoptPluginSolve load() {
  std::string tried;
  for (const auto& path : candidates()) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path.string() + " (missing)";
      continue;
    }
    // RTLD_NODELETE: the module stays mapped, so Ipopt's statics outlive every caller.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (handle == nullptr) {
      tried += "\n  " + path.string() + " (" + dlerror() + ")";
      continue;
    }
    auto version = reinterpret_cast<int (*)()>(dlsym(handle, "ejtune_ipopt_plugin_version"));
    auto solve = reinterpret_cast<IpoptPluginSolve>(dlsym(handle, "ejtune_ipopt_solve"));
    if (version == nullptr || solve == nullptr || version() != kIpoptPluginVersion) {
      tried += "\n  " + path.string() + " (not this version's plug-in)";
      dlclose(handle);
      continue;
    }
    return solve;
  }
  throw std::runtime_error("cannot load the Ipopt plug-in " + std::string(kPluginFile) +
                           " (stage 1 of tune); looked at:" + tried +
                           "\nset EJTUNE_IPOPT_PLUGIN to its path, or rebuild (ninja -C build)");
}

}  // namespace

IpoptOutcome solveWithIpopt(DenseNlp& nlp, const IpoptSettings& settings) {
  static std::once_flag once;
  static IpoptPluginSolve solve = nullptr;
  static std::string error;
  std::call_once(once, [] {
    try {
      solve = load();
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  });
  if (solve == nullptr) throw std::runtime_error(error);
  IpoptOutcome outcome;
  solve(nlp, settings, outcome);
  return outcome;
}

}  // namespace ejtune
