#include "tuner/stage1_ipopt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "analysis/conditions.hpp"
#include "tuner/dense_nlp.hpp"

namespace ejtune {

namespace {

constexpr double kTieBreak = 1e-3;     // weight of ρ_formula next to ln t_pred
constexpr double kKpMargin = 1e-3;     // (b): K_P ≥ α (1 + this)
constexpr double kGammaMargin = 1e-4;  // (a): γ ≤ γ_max (1 − this)
constexpr double kBetaMargin = 1e-4;   // (d): β ≤ β_max(γ) − this
constexpr double kInf = kNlpInfinity;

// Layout of x.
struct Layout {
  int n;
  int kp(int i) const { return i; }
  int kd(int i) const { return n + i; }
  int beta() const { return 2 * n; }
  int gamma() const { return 2 * n + 1; }
  int period() const { return 2 * n + 2; }
  int ramp() const { return 2 * n + 3; }
  int size() const { return 2 * n + 4; }
};

class Stage1Nlp final : public DenseNlp {
 public:
  Stage1Nlp(const Surrogate& surrogate, const Stage1Options& options, std::vector<double> start)
      : surrogate_(surrogate), o_(options), L_{static_cast<int>(options.stiffness.size())},
        start_(std::move(start)) {
    const SearchBounds& b = o_.bounds;
    const int n = L_.n;
    lower_.assign(L_.size(), 0.0);
    upper_.assign(L_.size(), 0.0);
    for (int i = 0; i < n; ++i) {
      lower_[L_.kd(i)] = std::log(b.kd_lower[i]);
      upper_[L_.kd(i)] = std::log(b.kd_upper[i]);
    }
    if (o_.strict) {
      const double gamma_max = gammaMax(o_.stiffness, o_.alpha);
      const double beta_max = betaMax(gamma_max * (1.0 - kGammaMargin));
      lower_[L_.beta()] = std::log(1e-6);
      upper_[L_.beta()] = std::log(beta_max);
      lower_[L_.gamma()] = 2.0 + 1e-6;
      upper_[L_.gamma()] = gamma_max * (1.0 - kGammaMargin);
      for (int i = 0; i < n; ++i) {
        lower_[L_.kp(i)] = std::log(o_.alpha * (1.0 + kKpMargin));
        upper_[L_.kp(i)] = std::log(b.kp_upper[i] * beta_max);
      }
    } else {  // β = 1 and γ unused: x holds ln K_P' directly
      lower_[L_.beta()] = upper_[L_.beta()] = 0.0;
      lower_[L_.gamma()] = upper_[L_.gamma()] = 3.0;
      for (int i = 0; i < n; ++i) {
        lower_[L_.kp(i)] = std::log(b.kp_lower[i]);
        upper_[L_.kp(i)] = std::log(b.kp_upper[i]);
      }
    }
    if (surrogate_.kind() == SurrogateKind::dwell) {
      lower_[L_.period()] = std::log(b.period.lower);
      upper_[L_.period()] = std::log(b.period.upper);
    } else {  // the settle model sets T itself
      lower_[L_.period()] = upper_[L_.period()] = start_[L_.period()];
    }
    lower_[L_.ramp()] = b.ramp.lower;
    upper_[L_.ramp()] = o_.with_ramp ? b.ramp.upper : b.ramp.lower;
    for (int k = 0; k < L_.size(); ++k) start_[k] = std::clamp(start_[k], lower_[k], upper_[k]);
  }

  int variables() const override { return L_.size(); }
  int constraints() const override { return (o_.strict ? 4 : 0) + L_.n; }

  void bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override {
    for (int k = 0; k < L_.size(); ++k) x_l[k] = lower_[k], x_u[k] = upper_[k];
    int row = 0;
    if (o_.strict) {
      // Relative margins of (a)–(d) (analysis/conditions), each ≥ a small positive number.
      g_l[row] = kGammaMargin, g_u[row++] = kInf;
      g_l[row] = kKpMargin, g_u[row++] = kInf;
      g_l[row] = 1e-6, g_u[row++] = kInf;
      g_l[row] = kBetaMargin, g_u[row++] = kInf;
    }
    for (int i = 0; i < L_.n; ++i) {  // ln K_P' = ln K_P − ln β within the K_P' range
      g_l[row] = std::log(o_.bounds.kp_lower[i]);
      g_u[row++] = std::log(o_.bounds.kp_upper[i]);
    }
  }

  void start(double* x) const override { std::copy(start_.begin(), start_.end(), x); }

  // The callbacks below run inside the Ipopt plug-in: none lets an exception out (dense_nlp.hpp).
  bool objective(const double* x, double& value) override try {
    value = objective(x);
    // Ipopt returns its last iterate; with an iteration budget that can be worse than where it
    // started (a rounding-level change in the plant once turned 7.3 s into 20 000 s). Keep the
    // best feasible point it tried.
    if (std::isfinite(value) && value < best_value_) {
      std::vector<double> point(x, x + L_.size());
      if (feasible(point)) best_value_ = value, best_point_ = std::move(point);
    }
    return std::isfinite(value);
  } catch (...) {
    return false;
  }

  bool keepGoing() override { return !(o_.cancel && o_.cancel->load()); }

  /// The best feasible point Ipopt evaluated (empty if none).
  const std::vector<double>& bestPoint() const { return best_point_; }
  double bestValue() const { return best_value_; }  ///< the objective there

  bool gradient(const double* x, double* grad) override try {
    // Forward differences: half the cost of central ones, and error O(h) ≈ 1e-6 relative is far
    // below what the line search resolves.
    const int n = L_.size();
    std::vector<double> y(x, x + n);
    const double center = objective(x);
    for (int k = 0; k < n; ++k) {
      grad[k] = 0.0;
      if (lower_[k] == upper_[k]) continue;
      const double h = 1e-6 * std::max(1.0, std::abs(y[k]));
      y[k] = x[k] + h <= upper_[k] ? x[k] + h : x[k] - h;
      grad[k] = (objective(y.data()) - center) / (y[k] - x[k]);
      y[k] = x[k];
    }
    return true;
  } catch (...) {
    return false;
  }

  void jacobian(const double* x, double* values) override try {  // central differences
    const int n = L_.size(), m = constraints();
    std::vector<double> y(x, x + n), plus(m), minus(m);
    for (int c = 0; c < n; ++c) {
      const double h = 1e-7 * std::max(1.0, std::abs(y[c]));
      y[c] = x[c] + h;
      constraintValues(y.data(), plus.data());
      y[c] = x[c] - h;
      constraintValues(y.data(), minus.data());
      y[c] = x[c];
      for (int r = 0; r < m; ++r) values[r * n + c] = (plus[r] - minus[r]) / (2.0 * h);
    }
  } catch (...) {
    std::fill(values, values + L_.size() * constraints(), std::numeric_limits<double>::quiet_NaN());
  }

  /// Whether x satisfies the bounds and the constraints (Ipopt's end point may not).
  bool feasible(const std::vector<double>& x) {
    const int n = L_.size(), m = constraints();
    std::vector<double> xl(n), xu(n), gl(m), gu(m), gv(m);
    bounds(xl.data(), xu.data(), gl.data(), gu.data());
    constraintValues(x.data(), gv.data());
    bool ok = true;
    for (int r = 0; r < m; ++r) ok = ok && gv[r] >= gl[r] - 1e-9 && gv[r] <= gu[r] + 1e-9;
    for (int k = 0; k < n; ++k) ok = ok && x[k] >= xl[k] - 1e-12 && x[k] <= xu[k] + 1e-12;
    return ok;
  }

  SurrogateGains gainsAt(const double* x) const {
    const int n = L_.n;
    SurrogateGains g;
    g.kp_over_beta.resize(n);
    g.kd.resize(n);
    const double beta = std::exp(x[L_.beta()]);
    for (int i = 0; i < n; ++i) {
      g.kp_over_beta[i] = std::exp(x[L_.kp(i)]) / beta;
      g.kd[i] = std::exp(x[L_.kd(i)]);
    }
    g.period = std::exp(x[L_.period()]);
    g.ramp = x[L_.ramp()];
    return g;
  }

  double objective(const double* x) {
    ++evaluations_;
    double value = std::log(surrogate_.objective(gainsAt(x)));
    if (o_.strict) value += kTieBreak * std::min(10.0, rhoBoundFormula(x[L_.gamma()], std::exp(x[L_.beta()])));
    return value;
  }

  void constraintValues(const double* x, double* g) override try {
    int row = 0;
    const int n = L_.n;
    if (o_.strict) {
      Eigen::VectorXd kp(n);
      for (int i = 0; i < n; ++i) kp[i] = std::exp(x[L_.kp(i)]);
      const ConditionMargins margin =
          conditionMargins(o_.stiffness, kp, std::exp(x[L_.beta()]), x[L_.gamma()], o_.alpha);
      g[row++] = margin.a / o_.stiffness.minCoeff();
      g[row++] = margin.b / o_.alpha;
      g[row++] = margin.c;
      g[row++] = margin.d;
    }
    for (int i = 0; i < n; ++i) g[row++] = x[L_.kp(i)] - x[L_.beta()];
  } catch (...) {
    std::fill(g, g + constraints(), std::numeric_limits<double>::quiet_NaN());
  }

  long evaluations_ = 0;

 private:
  const Surrogate& surrogate_;
  const Stage1Options& o_;
  Layout L_;
  std::vector<double> start_, lower_, upper_;
  double best_value_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_point_;
};

// Start points: a coarse grid K_P' = c K, K_D = ζ · 2√(K_P' B) (ζ: damping of the motor loop
// alone), T, S; the `count` best by the surrogate.
std::vector<std::vector<double>> startPoints(const Surrogate& surrogate, const Stage1Options& o,
                                             int count, long& evaluations) {
  const int n = static_cast<int>(o.stiffness.size());
  const Layout L{n};
  const SearchBounds& b = o.bounds;
  const double gamma0 = o.strict ? gammaMax(o.stiffness, o.alpha) * (1.0 - 1e-2) : 3.0;
  std::vector<std::pair<double, std::vector<double>>> ranked;
  for (double c : {0.1, 0.3, 1.0, 3.0})
    for (double zeta : {0.5, 1.0, 2.0})
      for (double period : {0.7, 1.5, 3.0})
        for (double ramp : {0.0, 1.0}) {
          if (!o.with_ramp && ramp > 0.0) continue;
          SurrogateGains g;
          g.kp_over_beta = (c * o.stiffness).cwiseMax(b.kp_lower).cwiseMin(b.kp_upper);
          if (o.strict)  // (b) and (d) together need K_P' > α/β_max
            g.kp_over_beta = g.kp_over_beta.cwiseMax(o.alpha * 1.01 / (0.98 * betaMax(gamma0)));
          g.kd = (2.0 * zeta * (g.kp_over_beta.cwiseProduct(o.rotor_inertia)).cwiseSqrt())
                     .cwiseMax(b.kd_lower).cwiseMin(b.kd_upper);
          g.period = std::clamp(period, b.period.lower, b.period.upper);
          g.ramp = std::clamp(ramp, b.ramp.lower, b.ramp.upper);
          if (surrogate.kind() == SurrogateKind::settle) g.period = surrogate.settlePeriod(g);
          ++evaluations;
          const double value = surrogate.objective(g);
          std::vector<double> x(L.size());
          const double beta = o.strict ? o.alpha * 1.01 / g.kp_over_beta.minCoeff() : 1.0;
          for (int i = 0; i < n; ++i) {
            x[L.kp(i)] = std::log(beta * g.kp_over_beta[i]);
            x[L.kd(i)] = std::log(g.kd[i]);
          }
          x[L.beta()] = std::log(beta);
          x[L.gamma()] = gamma0;
          x[L.period()] = std::log(g.period);
          x[L.ramp()] = g.ramp;
          ranked.emplace_back(value, std::move(x));
        }
  std::stable_sort(ranked.begin(), ranked.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<std::vector<double>> starts;
  for (auto& [value, x] : ranked) {
    // Distinct starts: skip one within a small distance of a chosen one.
    bool near = false;
    for (const auto& s : starts) {
      double d = 0.0;
      for (std::size_t k = 0; k < x.size(); ++k) d = std::max(d, std::abs(s[k] - x[k]));
      near = near || d < 0.3;
    }
    if (!near) starts.push_back(x);
    if (static_cast<int>(starts.size()) >= count) break;
  }
  return starts;
}

}  // namespace

nlohmann::json Stage1Result::toJson() const {
  return {{"method", "Ipopt (interior point, limited-memory Hessian, forward-difference gradient, central-difference Jacobian)"},
          {"found", found},
          {"predicted_time", predicted_time},
          {"runs", runs},
          {"evaluations", evaluations},
          {"statuses", statuses},
          {"seconds", seconds}};
}

Stage1Result runStage1(const Surrogate& surrogate, const Stage1Options& options) {
  const auto start = std::chrono::steady_clock::now();
  Stage1Result result;
  const int n = static_cast<int>(options.stiffness.size());
  const Layout L{n};
  auto starts = startPoints(surrogate, options, std::max(1, options.starts), result.evaluations);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& x0 : starts) {
    if (options.cancel && options.cancel->load()) break;  // Ctrl-C: the runs so far are the result
    Stage1Nlp nlp(surrogate, options, x0);
    IpoptSettings settings;
    settings.max_iterations = options.max_iterations;
    // The iteration limit is the budget (reproducible); CPU time is only a guard.
    settings.max_cpu_seconds = std::max(0.5, 3.0 * options.max_seconds / starts.size());
    const IpoptOutcome outcome = solveWithIpopt(nlp, settings);
    if (!outcome.initialized) {
      result.statuses.push_back(outcome.status);
      continue;
    }
    ++result.runs;
    result.evaluations += nlp.evaluations_;
    result.statuses.push_back(outcome.status);
    std::vector<double> x = outcome.x;
    bool feasible = !x.empty() && nlp.feasible(x);
    double value = feasible ? nlp.objective(x.data()) : std::numeric_limits<double>::infinity();
    const std::vector<double>& tried = nlp.bestPoint();
    bool from_trials = false;
    if (!tried.empty() && nlp.bestValue() < value)
      x = tried, value = nlp.bestValue(), feasible = true, from_trials = true;
    if (options.progress && options.on_progress) {
      std::ostringstream line;
      line << "tune: stage 1 run " << result.runs << ": " << outcome.status << ", predicted " << std::exp(value)
           << " s" << (!feasible ? " (no feasible point)" : from_trials ? " (best point tried, not the last)" : "");
      options.on_progress(line.str());
    }
    if (!feasible || !(value < best)) continue;
    best = value;
    result.found = true;
    const SurrogateGains g = nlp.gainsAt(x.data());
    result.candidate.kp_over_beta = g.kp_over_beta;
    result.candidate.kd = g.kd;
    result.candidate.trigger.kind = UpdateTrigger::Kind::timer;
    result.candidate.trigger.period =
        surrogate.kind() == SurrogateKind::settle ? surrogate.settlePeriod(g) : g.period;
    result.candidate.ramp = g.ramp;
    result.beta = std::exp(x[L.beta()]);
    result.gamma = x[L.gamma()];
    result.predicted_time = surrogate.objective(g);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ejtune
