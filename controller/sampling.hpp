// The robot's digital controller (SPEC §2 "A digital controller", §9 `controller:`): how often it
// samples, how late its torque arrives, how it estimates the motor velocity, and what its encoders
// add. Plain data, Eigen-free, shared by the arm file, the simulator and the deployable controller.
// The law it samples is docs/digital_controller.md.
#pragma once

#include <cmath>
#include <cstdint>

namespace ejtune {

struct Sampling {
  double rate = 0.0;             ///< Hz; 0: the continuous-time law (the seed's idealisation)
  int delay = 1;                 ///< samples between the measurement and its torque
  double velocity_filter = 0.0;  ///< Hz, first-order low-pass on the backward difference (0: none)
  double position_noise = 0.0;   ///< rad, standard deviation on θ and q (simulation only)
  double quantization = 0.0;     ///< rad, encoder resolution (simulation only; 0: none)
  std::uint64_t noise_seed = 1;  ///< the noise's seed: runs are reproducible

  bool sampled() const { return rate > 0.0; }
  double period() const { return 1.0 / rate; }
  /// The low-pass's gain per sample, a = 1 − exp(−2π f_c Δt) (1: no filter).
  double filterGain() const {
    return velocity_filter > 0.0 ? 1.0 - std::exp(-2.0 * M_PI * velocity_filter / rate) : 1.0;
  }
  bool operator==(const Sampling&) const = default;
};

/// The largest delay accepted [samples]. Torque interfaces deliver within 1-3 samples; and the
/// sampled-loop analysis carries N states per sample of delay, so its eigenvalue solve grows as
/// (5N + dN)³: at d = 20 on 7 joints a 175 × 175 matrix (~10 ms, 0.5 s for tune's 52 rest
/// points a candidate); at the 1000 this was, a 7035 × 7035 one, minutes per candidate.
inline constexpr int kMaxDelay = 20;
/// The rates accepted [Hz] (issue 25: 1 MHz made a 12-s run take 36 s, 1e-9 Hz held the first
/// torque for the whole run). Beyond 100 kHz, 250 times the iiwa's fastest elastic mode (380 Hz),
/// a robot's loop is continuous for every purpose, and every sample costs at least one integration
/// step; below 1 Hz the torque is held for longer than any move takes: a hold, not a controller.
inline constexpr double kMinRate = 1.0;
inline constexpr double kMaxRate = 1e5;

}  // namespace ejtune
