// The rules a digital controller's settings obey (SPEC §2, §9 `controller:`), in one place for the
// arm file's block, the command line's flags and the library's options.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "controller/sampling.hpp"
#include "model/option_problem.hpp"

namespace YAML { class Node; }

namespace ejtune {

/// The first setting out of its domain, named as the arm file's key (member) and the flag; nullopt
/// for a continuous controller (rate 0) or one whose settings are all in.
std::optional<OptionProblem> samplingProblem(const Sampling& sampling);

/// Reads the arm file's `controller:` mapping (keys rate, delay, velocity_filter, position_noise,
/// quantization). Throws InputError naming path, line and `controller.KEY`.
Sampling readSamplingBlock(const YAML::Node& node, const std::string& path);

/// {"rate", "delay", "velocity_filter", "position_noise", "quantization", "noise_seed"}; null for
/// the continuous law.
nlohmann::json samplingJson(const Sampling& sampling);

/// "1000 Hz, delay 1 sample, ..." for reports; "continuous time" for rate 0.
std::string samplingText(const Sampling& sampling);

}  // namespace ejtune
