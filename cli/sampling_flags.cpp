#include "cli/sampling_flags.hpp"

#include <cmath>

#include "cli/common.hpp"
#include "model/sampling_rules.hpp"

namespace ejtune::cli {

void addSamplingFlags(CLI::App* sub, SamplingFlags& f) {
  const std::string group = "Digital controller (SPEC §2; overrides the arm's controller: block)";
  sub->add_option("--control-rate", f.rate, "sample rate of the robot's controller [Hz] (0: continuous time)")->group(group);
  sub->add_option("--delay", f.delay, "samples between the measurement and its torque (default 1 with a rate)")->group(group);
  sub->add_option("--velocity-filter", f.velocity_filter,
                  "first-order low-pass on the differenced motor velocity [Hz] (0: none)")->group(group);
  sub->add_option("--position-noise", f.position_noise, "encoder noise, standard deviation on θ and q [rad]")->group(group);
  sub->add_option("--quantization", f.quantization, "encoder resolution [rad] (0: exact)")->group(group);
  sub->add_option("--noise-seed", f.noise_seed, "seed of the encoder noise (default 1)")->group(group);
  sub->add_flag("--continuous", f.continuous, "ignore the arm's controller: block: the continuous-time law")->group(group);
}

namespace {

double nonNegative(const std::string& text, const std::string& flag) {
  const double v = parseScalarFlag(text, flag);
  if (!(v >= 0.0) || !std::isfinite(v)) throw InputError(flag, 0, flag, "must be a non-negative number");
  return v;
}

}  // namespace

void applySamplingFlags(const SamplingFlags& f, Arm& arm) {
  const bool digital_flags = !f.delay.empty() || !f.velocity_filter.empty() || !f.position_noise.empty() ||
                             !f.quantization.empty() || !f.noise_seed.empty();
  if (f.continuous) {
    if (digital_flags || !f.rate.empty())
      throw InputError("--continuous", 0, "--continuous", "takes no digital-controller flags with it (they need a rate)");
    arm.sampling = Sampling{};
    return;
  }
  Sampling s = arm.sampling;
  if (!f.rate.empty()) s.rate = nonNegative(f.rate, "--control-rate");
  if (!f.delay.empty()) {
    const double d = nonNegative(f.delay, "--delay");
    if (d != std::floor(d) || d > kMaxDelay)
      throw InputError("--delay", 0, "--delay", "must be a whole number of samples in [0, " + std::to_string(kMaxDelay) + "]");
    s.delay = static_cast<int>(d);
  }
  if (!f.velocity_filter.empty()) s.velocity_filter = nonNegative(f.velocity_filter, "--velocity-filter");
  if (!f.position_noise.empty()) s.position_noise = nonNegative(f.position_noise, "--position-noise");
  if (!f.quantization.empty()) s.quantization = nonNegative(f.quantization, "--quantization");
  if (!f.noise_seed.empty()) {
    const double seed = nonNegative(f.noise_seed, "--noise-seed");
    if (seed != std::floor(seed) || seed > 9.007199254740992e15)
      throw InputError("--noise-seed", 0, "--noise-seed", "must be a whole number in [0, 2^53]");
    s.noise_seed = static_cast<std::uint64_t>(seed);
  }
  if (!s.sampled() && digital_flags)
    throw InputError("--control-rate", 0, "--control-rate",
                     "is needed with --delay, --velocity-filter, --position-noise, --quantization or --noise-seed "
                     "(the arm has no controller: block)");
  if (const auto problem = samplingProblem(s)) throw flagError(*problem);
  arm.sampling = s.sampled() ? s : Sampling{};
}

}  // namespace ejtune::cli
