// The digital controller's flags (SPEC §2, §8): --control-rate, --delay, --velocity-filter,
// --position-noise, --quantization, --noise-seed and --continuous, on simulate, verify, tune,
// check and region. They override the arm file's `controller:` block key by key.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "model/arm.hpp"

namespace ejtune::cli {

struct SamplingFlags {
  std::string rate, delay, velocity_filter, position_noise, quantization, noise_seed;
  bool continuous = false;  ///< --continuous: ignore the arm's block (the seed's idealisation)
};

void addSamplingFlags(CLI::App* sub, SamplingFlags& flags);

/// arm.sampling with the flags applied; exit-2 InputError naming the flag for a bad value, for a
/// digital setting without a rate, and for --continuous with digital settings.
void applySamplingFlags(const SamplingFlags& flags, Arm& arm);

}  // namespace ejtune::cli
