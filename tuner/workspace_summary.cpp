#include "tuner/workspace_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "model/text_format.hpp"

namespace ejtune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kConfidence = 0.95;

// P(X ≤ k) for X ~ Binomial(n, p), summed in log space (n up to thousands without overflow).
double binomialCdf(int k, int n, double p) {
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return k >= n ? 1.0 : 0.0;
  double sum = 0.0;
  for (int i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) + i * std::log(p) +
                    (n - i) * std::log1p(-p));
  return sum;
}

nlohmann::json finiteOrNull(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json();
}

std::string timeText(const std::optional<double>& v) {
  if (!v) return "-";
  if (!std::isfinite(*v)) return "not converged";
  std::ostringstream s;
  s.precision(3);
  s << *v << " s";
  return s.str();
}

}  // namespace

double failureUpperBound95(int failures, int trials) {
  if (trials <= 0 || failures >= trials) return 1.0;
  failures = std::max(failures, 0);
  const double alpha = 1.0 - kConfidence;
  if (failures == 0) return 1.0 - std::pow(alpha, 1.0 / trials);  // the closed form
  // The CDF falls from 1 to 0 as p goes from 0 to 1: bisect to double precision.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (binomialCdf(failures, trials, mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::optional<double> quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(h));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  const double fraction = h - static_cast<double>(below);
  if (fraction == 0.0 || !std::isfinite(values[below])) return values[below];
  return values[below] + fraction * (values[above] - values[below]);  // ∞ when the upper one is
}

WorkspaceSummary summarizeWorkspace(const std::vector<ScenarioOutcome>& outcomes, std::uint64_t seed,
                                    const std::string& source) {
  WorkspaceSummary w;
  w.pairs = static_cast<int>(outcomes.size());
  w.seed = seed;
  w.source = source;
  // A pair that did not converge counts as t_c = ∞: the quantiles it reaches are "not converged".
  std::vector<double> times;
  for (const ScenarioOutcome& o : outcomes) {
    w.converged += o.converged ? 1 : 0;
    w.within_limits += o.withinLimits() ? 1 : 0;
    times.push_back(o.converged && o.convergence_time ? *o.convergence_time : kInf);
    for (auto [peak, of] : {std::pair{&w.peak_demanded_torque, &o.peak_demanded_torque},
                            std::pair{&w.peak_speed, &o.peak_speed}}) {
      if (of->size() == 0) continue;
      *peak = peak->size() == of->size() ? Eigen::VectorXd(peak->cwiseMax(*of)) : *of;
    }
  }
  w.failure_bound_95 = failureUpperBound95(w.pairs - w.converged, w.pairs);
  w.median_time = quantile(times, 0.5);
  w.p90_time = quantile(times, 0.9);
  w.worst_time = quantile(times, 1.0);
  return w;
}

nlohmann::json WorkspaceSummary::toJson() const {
  return {{"pairs", pairs},
          {"converged", converged},
          {"within_limits", within_limits},
          {"failure_bound_95", failure_bound_95},
          {"median_time", finiteOrNull(median_time)},
          {"p90_time", finiteOrNull(p90_time)},
          {"worst_time", finiteOrNull(worst_time)},
          {"seed", seed},
          {"source", source}};
}

std::string WorkspaceSummary::briefReport() const {
  std::ostringstream s;
  s << "workspace (" << pairs << " pairs from " << (source == "joint domain" ? "the joint domain" : source) << ", seed "
    << seed << "): " << converged << "/"
    << pairs << " converged, failure probability ≤ " << 100.0 * failure_bound_95 << " % (95 %); t_c median "
    << timeText(median_time) << ", p90 " << timeText(p90_time) << ", worst " << timeText(worst_time);
  return s.str();
}

std::optional<std::string> unboundedActuatorWarning(const ActuatorLimits& limits, const WorkspaceSummary& sample) {
  const bool torque = limits.torque.size() > 0, speed = limits.speed.size() > 0;
  if (torque && speed) return std::nullopt;
  std::ostringstream s;
  s.precision(4);
  s << "the arm declares no " << (torque ? "" : "torque") << (!torque && !speed ? " or " : "") << (speed ? "" : "speed")
    << " limit: the tuned gains assume unbounded actuators";
  if (sample.pairs > 0 && sample.peak_demanded_torque.size() > 0) {
    Eigen::Index jt = 0, js = 0;
    const double t = sample.peak_demanded_torque.maxCoeff(&jt), v = sample.peak_speed.maxCoeff(&js);
    s << "; on the " << sample.pairs << " workspace pairs they demand up to " << t << " Nm (joint " << jt + 1
      << ") and reach " << v << " rad/s (joint " << js + 1 << ")";
  }
  s << "; bound them with " << (torque ? "" : "--torque-limit") << (!torque && !speed ? " and " : "")
    << (speed ? "" : "--speed-limit") << " (or joints.torque_limit / speed_limit in the arm file)";
  return s.str();
}

}  // namespace ejtune
