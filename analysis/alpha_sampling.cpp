#include "analysis/alpha_sampling.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace ejtune {

namespace {

// Top 53 bits of a 64-bit integer as a double in [0, 1).
double unitInterval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1p-53; }

// Keeps the `keep` largest values, best first, at most one per neighbourhood (‖Δq‖∞ < 0.25 rad)
// so that polishing starts from different hills. keep is small: linear scans are fine.
void offer(std::vector<AlphaPoint>& leaders, int keep, double value, const Eigen::VectorXd& q) {
  if (static_cast<int>(leaders.size()) == keep && value <= leaders.back().value) return;
  for (auto it = leaders.begin(); it != leaders.end(); ++it) {
    if ((it->q - q).cwiseAbs().maxCoeff() >= 0.25) continue;
    if (value <= it->value) return;
    leaders.erase(it);  // the same hill, higher up: replace it
    break;
  }
  auto at = std::upper_bound(leaders.begin(), leaders.end(), value,
                             [](double v, const AlphaPoint& p) { return v > p.value; });
  leaders.insert(at, AlphaPoint{value, q});
  if (static_cast<int>(leaders.size()) > keep) leaders.pop_back();
}

}  // namespace

SamplingOutcome sampleAlpha(const AlphaObjective& objective, const AlphaDomain& domain, long samples,
                            std::uint64_t seed, AlphaOptions::Sampler sampler, int keep,
                            double max_seconds, const ProgressLine& progress, const std::atomic<bool>* cancel) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  double next_report = 1.0;
  const int n = domain.dof();
  keep = std::max(keep, 1);
  SamplingOutcome out;
  std::mt19937_64 random(seed);
  Eigen::VectorXd shift(n);
  for (int i = 0; i < n; ++i) shift[i] = unitInterval(random());
  boost::random::sobol sobol(n);
  const Eigen::VectorXd width = domain.upper - domain.lower;
  Eigen::VectorXd u(n), q(n);
  long k = 0;
  for (; k < samples; ++k) {
    if ((k & 4095) == 4095) {
      const double t = elapsed();
      if (t >= max_seconds || (cancel != nullptr && cancel->load())) break;
      if (progress && t >= next_report) {
        progress(formatLine("alpha: sampling: %.0f s, %ld of %ld samples, best %.10g", t, k, samples,
                            out.leaders.front().value));
        next_report = t + 1.0;
      }
    }
    for (int i = 0; i < n; ++i) {
      if (sampler == AlphaOptions::Sampler::sobol) {
        const double x = unitInterval(sobol()) + shift[i];
        u[i] = x >= 1.0 ? x - 1.0 : x;
      } else {
        u[i] = unitInterval(random());
      }
    }
    q = domain.lower + u.cwiseProduct(width);
    if (static_cast<int>(out.leaders.size()) == keep && !objective.mayExceed(q, out.leaders.back().value)) continue;
    offer(out.leaders, keep, objective.value(q), q);
  }
  out.samples = k;
  if (!out.leaders.empty()) out.best = out.leaders.front();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ejtune
