#include "tuner/surrogate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "tuner/dwell_map.hpp"

namespace ejtune {

namespace {
constexpr double kSettleFactor = 0.02;  // 2 % settling
constexpr double kWorstCaseNorm = 8.0;  // p of the p-norm that smooths the worst case
constexpr double kUnstableTime = 1e6;   // [s] the objective where the linear loop is unstable
}  // namespace

std::string toString(SurrogateKind kind) { return kind == SurrogateKind::dwell ? "dwell" : "settle"; }

double contractionRate(double rho) {
  constexpr double rho_c = 0.99;
  if (rho <= rho_c) return -std::log(std::max(rho, 1e-300));
  return std::max(1e-4, -std::log(rho_c) - (rho - rho_c) / rho_c);
}

Surrogate::Surrogate(const ElasticJointPlant& plant, const std::vector<Scenario>& scenarios,
                     double tolerance, SurrogateKind kind, RhoLocal rho_local)
    : tolerance_(tolerance), kind_(kind), rho_local_(std::move(rho_local)) {
  const int n = plant.dof();
  for (const Scenario& s : scenarios) {
    Case c;
    c.linear = linearizePlant(plant, s.qd);
    const Eigen::VectorXd x_star = plant.restingState(s.qd);
    Eigen::VectorXd g(n);
    plant.rigid().gravity(s.qd, g);
    c.z0.resize(6 * n);
    c.z0.head(4 * n) = plant.restingState(s.q0) - x_star;  // ξ0
    c.z0.segment(4 * n, n) = -g;                            // w0 = u_0 − g(q_d), u_0 = 0
    c.z0.tail(n) = s.qd - x_star.segment(n, n);             // d0 = θ_{d,0} − θ*, θ_{d,0} = q_d
    c.start_error = (s.qd - s.q0).cwiseAbs().maxCoeff();
    cases_.push_back(std::move(c));
  }
}

void Surrogate::setSampling(const Sampling& sampling) {
  sampling_ = sampling;
  if (sampling.sampled())
    for (Case& c : cases_) c.held = zeroOrderHold(c.linear, sampling.period());
}

double Surrogate::decayRate(const Case& c, const SurrogateGains& g) const {
  if (!sampling_.sampled()) return closedLoopModes(closedLoopMatrix(c.linear, g.kp_over_beta, g.kd)).decay_rate;
  const double rho = spectralRadius(sampledLoopMatrix(c.held, g.kp_over_beta, g.kd, sampling_));
  return rho > 0.0 ? -std::log(rho) * sampling_.rate : std::numeric_limits<double>::infinity();
}

double Surrogate::dwellTime(const Case& c, const SurrogateGains& g, double* rho, double* iterations) const {
  if (sampling_.sampled() && !(decayRate(c, g) > 0.0)) return kUnstableTime;  // unstable as sampled
  const Eigen::MatrixXd M = dwellIterationMap(c.linear, g.kp_over_beta, g.kd, g.period, g.ramp);
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(M, false);
  const double r = solver.eigenvalues().cwiseAbs().maxCoeff();
  const int n = static_cast<int>(g.kd.size());
  const double first_error = (M * c.z0).head(n).cwiseAbs().maxCoeff();  // e_1
  const double count = 1.0 + std::log1p(first_error / tolerance_) / contractionRate(r);
  if (rho) *rho = r;
  if (iterations) *iterations = count;
  return std::isfinite(count) ? g.period * count : kUnstableTime;
}

double Surrogate::settleTime(const Case& c, const SurrogateGains& g, double* rho, double* iterations) const {
  const double sigma = decayRate(c, g);
  if (!(sigma > 0.0)) return kUnstableTime;
  const double settle = std::log(1.0 / kSettleFactor) / sigma;
  // ρ_local depends on K_P and β only through K_P/β: β = 1 stands for any split.
  const IterativeGains gains{g.kp_over_beta, g.kd, 1.0};
  const double r = rho_local_ ? rho_local_(gains, c.linear.q_desired) : 0.0;
  const double count = 1.0 + std::log1p(c.start_error / tolerance_) / contractionRate(r);
  if (rho) *rho = r;
  if (iterations) *iterations = count;
  return std::min(kUnstableTime, settle * count);
}

double Surrogate::objective(const SurrogateGains& g) const {
  // p-norm of the per-scenario times, scaled by the largest for range safety.
  std::vector<double> times;
  times.reserve(cases_.size());
  for (const Case& c : cases_)
    times.push_back(kind_ == SurrogateKind::dwell ? dwellTime(c, g, nullptr, nullptr)
                                                  : settleTime(c, g, nullptr, nullptr));
  const double worst = *std::max_element(times.begin(), times.end());
  if (times.size() == 1 || !(worst > 0.0)) return worst;
  double sum = 0.0;
  for (double t : times) sum += std::pow(t / worst, kWorstCaseNorm);
  return worst * std::pow(sum, 1.0 / kWorstCaseNorm);
}

double Surrogate::settlePeriod(const SurrogateGains& g) const {
  double period = 0.0;
  for (const Case& c : cases_) {
    const ClosedLoopModes modes = closedLoopModes(closedLoopMatrix(c.linear, g.kp_over_beta, g.kd));
    period = std::max(period, modes.settlingTime(kSettleFactor));
  }
  return period;
}

void Surrogate::keepWorst(const SurrogateGains& g, std::size_t count) {
  if (cases_.size() <= count) return;
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t k = 0; k < cases_.size(); ++k)
    ranked.emplace_back(kind_ == SurrogateKind::dwell ? dwellTime(cases_[k], g, nullptr, nullptr)
                                                      : settleTime(cases_[k], g, nullptr, nullptr), k);
  std::stable_sort(ranked.begin(), ranked.end(), [](auto& a, auto& b) { return a.first > b.first; });
  std::vector<Case> kept;
  for (std::size_t k = 0; k < count; ++k) kept.push_back(cases_[ranked[k].second]);
  cases_ = std::move(kept);
}

Prediction Surrogate::predict(const GainSet& set) const {
  SurrogateGains g{set.gains.kp / set.gains.beta, set.gains.kd, set.trigger.period, set.ramp};
  Prediction p;
  p.surrogate = toString(kind_);
  p.period = kind_ == SurrogateKind::dwell ? g.period : settlePeriod(g);
  p.decay_rate = std::numeric_limits<double>::infinity();
  double settle_worst = 0.0, rho_local_worst = 0.0;
  for (const Case& c : cases_) {
    double rho = 0.0, count = 0.0;
    const double t = dwellTime(c, g, &rho, &count);
    p.rho_dwell = std::max(p.rho_dwell, rho);
    if (kind_ == SurrogateKind::dwell && t >= p.time) p.time = t, p.iterations = count;
    const ClosedLoopModes modes = closedLoopModes(closedLoopMatrix(c.linear, g.kp_over_beta, g.kd));
    p.decay_rate = std::min(p.decay_rate, modes.decay_rate);
    if (rho_local_) {
      double rl = 0.0, n_local = 0.0;
      const double ts = settleTime(c, g, &rl, &n_local);
      rho_local_worst = std::max(rho_local_worst, rl);
      settle_worst = std::max(settle_worst, ts);
      if (kind_ == SurrogateKind::settle && ts >= p.time) p.time = ts, p.iterations = n_local;
    }
  }
  p.settling_time = p.decay_rate > 0.0 ? std::log(1.0 / kSettleFactor) / p.decay_rate
                                       : std::numeric_limits<double>::infinity();
  if (rho_local_) p.rho_local = rho_local_worst, p.settle_model_time = settle_worst;
  return p;
}

nlohmann::json Prediction::toJson() const {
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j = {{"surrogate", surrogate},
                      {"time", finite(time)},
                      {"period", finite(period)},
                      {"iterations", finite(iterations)},
                      {"rho_dwell", finite(rho_dwell)},
                      {"decay_rate", finite(decay_rate)},
                      {"settling_time", finite(settling_time)}};
  j["rho_local"] = rho_local ? finite(*rho_local) : nlohmann::json();
  j["settle_model_time"] = settle_model_time ? finite(*settle_model_time) : nlohmann::json();
  return j;
}

std::string Prediction::briefReport() const {
  std::ostringstream s;
  s << "predicted (" << surrogate << " model): " << time << " s, " << iterations << " iterations of "
    << period << " s; ρ_T " << rho_dwell << ", slowest mode σ " << decay_rate << " 1/s (2 % in "
    << settling_time << " s)";
  if (rho_local) s << ", ρ_local " << *rho_local << " (settle model " << *settle_model_time << " s)";
  return s.str();
}

}  // namespace ejtune
