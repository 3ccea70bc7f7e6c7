// Runs the Ipopt plug-in (tuner/ipopt/ipopt_plugin.cpp) through model/plugin.hpp.
#include "model/plugin.hpp"
#include "tuner/dense_nlp.hpp"

#ifndef EJTUNE_IPOPT_PLUGIN_BUILD_PATH
#define EJTUNE_IPOPT_PLUGIN_BUILD_PATH ""
#endif

namespace ejtune {

IpoptOutcome solveWithIpopt(DenseNlp& nlp, const IpoptSettings& settings) {
  static const PluginSpec spec{"libejtune_ipopt.so", "EJTUNE_IPOPT_PLUGIN", EJTUNE_IPOPT_PLUGIN_BUILD_PATH,
                               "ejtune_ipopt_solve", kIpoptPluginVersion, "stage 1 of tune"};
  const auto solve = reinterpret_cast<IpoptPluginSolve>(pluginEntry(spec));
  IpoptOutcome outcome;
  solve(nlp, settings, outcome);
  return outcome;
}

}  // namespace ejtune
