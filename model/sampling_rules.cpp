#include "model/sampling_rules.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>
#include <string>

#include "model/yaml_reader.hpp"

namespace ejtune {

std::optional<OptionProblem> samplingProblem(const Sampling& s) {
  if (!s.sampled()) return std::nullopt;
  if (!(s.rate >= kMinRate && s.rate <= kMaxRate))
    return OptionProblem{"rate", "control-rate",
                         "must be in [1, 1e5] Hz (0 or --continuous: the continuous law)"};
  if (s.delay < 0 || s.delay > kMaxDelay)
    return OptionProblem{"delay", "delay", "must be a whole number of samples in [0, " + std::to_string(kMaxDelay) + "]"};
  // Above the Nyquist frequency a first-order low-pass filters nothing the loop can see.
  if (!(s.velocity_filter >= 0.0) || !std::isfinite(s.velocity_filter))
    return OptionProblem{"velocity_filter", "velocity-filter", "must be a non-negative frequency in Hz (0: no filter)"};
  if (!(s.position_noise >= 0.0) || !(s.position_noise < 1.0))
    return OptionProblem{"position_noise", "position-noise", "must be in [0, 1) rad"};
  if (!(s.quantization >= 0.0) || !(s.quantization < 1.0))
    return OptionProblem{"quantization", "quantization", "must be in [0, 1) rad (0: exact encoders)"};
  return std::nullopt;
}

Sampling readSamplingBlock(const YAML::Node& node, const std::string& path) {
  const YamlFieldReader r(path);
  r.requireMap(node, "controller");
  r.rejectUnknownKeys(node, "controller.", {"rate", "delay", "velocity_filter", "position_noise", "quantization"});
  if (!node["rate"]) r.fail(node, "controller.rate", "is required (Hz)");
  Sampling s;
  s.rate = r.positive(node["rate"], "controller.rate");
  if (const YAML::Node delay = node["delay"]) {
    const double d = r.number(delay, "controller.delay");
    if (d != std::floor(d)) r.fail(delay, "controller.delay", "must be a whole number of samples");
    s.delay = d < 0 || d > kMaxDelay ? -1 : static_cast<int>(d);
  }
  if (node["velocity_filter"]) s.velocity_filter = r.number(node["velocity_filter"], "controller.velocity_filter");
  if (node["position_noise"]) s.position_noise = r.number(node["position_noise"], "controller.position_noise");
  if (node["quantization"]) s.quantization = r.number(node["quantization"], "controller.quantization");
  if (const auto problem = samplingProblem(s)) r.fail(node[problem->member], "controller." + problem->member, problem->message);
  return s;
}

nlohmann::json samplingJson(const Sampling& s) {
  if (!s.sampled()) return nullptr;
  return {{"rate", s.rate}, {"delay", s.delay}, {"velocity_filter", s.velocity_filter},
          {"position_noise", s.position_noise}, {"quantization", s.quantization}, {"noise_seed", s.noise_seed}};
}

std::string samplingText(const Sampling& s) {
  if (!s.sampled()) return "continuous time";
  std::ostringstream out;
  out << s.rate << " Hz, delay " << s.delay << (s.delay == 1 ? " sample" : " samples") << ", velocity "
      << (s.velocity_filter > 0 ? "differenced, low-pass " + std::to_string(s.velocity_filter) + " Hz" : "differenced");
  if (s.position_noise > 0) out << ", noise " << s.position_noise << " rad";
  if (s.quantization > 0) out << ", encoders " << s.quantization << " rad";
  return out.str();
}

}  // namespace ejtune
