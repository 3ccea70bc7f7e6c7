#include "analysis/static_map_gain.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "analysis/simulation_result.hpp"  // toJsonArray
#include "analysis/static_map.hpp"

namespace ejtune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::array<int, kMaxDof> kPrimes = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};

// Van der Corput radical inverse of `index` in `base`: the Halton sequence's coordinate.
double radicalInverse(long index, int base) {
  double value = 0.0, scale = 1.0 / base;
  for (; index > 0; index /= base, scale /= base) value += scale * static_cast<double>(index % base);
  return value;
}

struct Sample {
  double gain;
  Eigen::VectorXd q;
};

struct RefineData {
  const RigidBodyModel* model;
  const Eigen::VectorXd* ks;
  long* evaluations;
};

double refineObjective(const std::vector<double>& x, std::vector<double>&, void* data) {
  const auto* d = static_cast<const RefineData*>(data);
  ++*d->evaluations;
  const double gain = mapLocalGain(*d->model, *d->ks, Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()));
  return std::isfinite(gain) ? gain : 1e6;  // NLopt wants finite values; any indefinite q ends the search anyway
}

}  // namespace

double mapLocalGain(const RigidBodyModel& model, const Eigen::VectorXd& series_stiffness,
                    const Eigen::VectorXd& q) {
  const MapSpectrum spectrum = mapSpectrum(model, series_stiffness, q);
  // μ ≤ −1 somewhere ⇔ G + K_s not positive definite: no well-defined map around q.
  return spectrum.hessian_min_eigenvalue > 0.0 ? spectrum.spectral_radius : kInf;
}

GlobalGainResult estimateGlobalGain(const Arm& arm, const IterativeGains& gains, double alpha,
                                    const GlobalGainOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int n = arm.dof();
  const RigidBodyModel& model = *arm.rigid;
  const Eigen::VectorXd ks = seriesStiffness(arm.drives.stiffness, gains);
  GlobalGainResult r;
  r.alpha = alpha;
  r.series_stiffness_min = ks.minCoeff();
  r.series_ratio = alpha / r.series_stiffness_min;
  r.series_bound = r.series_ratio < 1.0 ? r.series_ratio / (1.0 - r.series_ratio) : kInf;

  Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, -M_PI), upper = Eigen::VectorXd::Constant(n, M_PI);
  if (arm.limits) lower = arm.limits->lower, upper = arm.limits->upper;

  // Scrambled Halton samples (Cranley–Patterson shift from the seed); keep the best few.
  std::mt19937_64 rng(options.seed);
  Eigen::VectorXd shift(n);
  for (int i = 0; i < n; ++i) shift[i] = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  std::vector<Sample> best;
  const size_t keep = static_cast<size_t>(std::max(1, options.local_starts));
  Eigen::VectorXd q(n);
  r.estimate = -1.0;
  for (long k = 1; k <= options.samples; ++k) {
    for (int i = 0; i < n; ++i) {
      const double unit = std::fmod(radicalInverse(k, kPrimes[i]) + shift[i], 1.0);
      q[i] = lower[i] + unit * (upper[i] - lower[i]);
    }
    const double gain = mapLocalGain(model, ks, q);
    ++r.evaluations;
    if (gain > r.estimate) r.estimate = gain, r.argmax = q;
    if (!std::isfinite(gain)) {
      r.defined_everywhere = false;
      break;  // no contraction estimate can be smaller than +∞
    }
    if (best.size() < keep || gain > best.back().gain) {
      best.push_back({gain, q});
      std::sort(best.begin(), best.end(), [](const Sample& a, const Sample& b) { return a.gain > b.gain; });
      if (best.size() > keep) best.pop_back();
    }
  }

  // Local refinement of the best samples (the gain is a max of eigenvalue functions: derivative-free).
  if (r.defined_everywhere && options.local_starts > 0) {
    RefineData data{&model, &ks, &r.evaluations};
    for (const Sample& s : best) {
      nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(n));
      std::vector<double> lo(n), hi(n), x(s.q.data(), s.q.data() + n);
      for (int i = 0; i < n; ++i) {
        // On the torus gain is 2π-periodic: one period around the start is the whole domain.
        lo[i] = arm.limits ? lower[i] : s.q[i] - M_PI;
        hi[i] = arm.limits ? upper[i] : s.q[i] + M_PI;
      }
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_max_objective(refineObjective, &data);
      opt.set_maxeval(options.local_evaluations);
      opt.set_xtol_abs(1e-10);
      opt.set_initial_step(0.05 * (upper - lower).minCoeff());
      double value = s.gain;
      try {
        opt.optimize(x, value);
      } catch (const std::exception&) {  // roundoff-limited and friends: keep the best point seen
      }
      const Eigen::VectorXd qx = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
      const double gain = mapLocalGain(model, ks, qx);
      if (gain > r.estimate) r.estimate = gain, r.argmax = qx;
      if (!std::isfinite(gain)) {
        r.defined_everywhere = false;
        break;
      }
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json GlobalGainResult::toJson() const {
  auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  return {{"estimate", finite(estimate)},
          {"estimate_proven", false},
          {"argmax", toJsonArray(argmax)},
          {"defined_everywhere", defined_everywhere},
          {"contracts_estimated", contractsEstimated()},
          {"series_stiffness_min", series_stiffness_min},
          {"series_ratio", series_ratio},
          {"series_bound", finite(series_bound)},
          {"series_bound_proven", true},
          {"contracts_proven", contractsProven()},
          {"evaluations", evaluations},
          {"seconds", seconds}};
}

std::string GlobalGainResult::briefReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "global map gain: estimate " << estimate << " (sampled, not proven), series bound "
    << series_bound << " (proven)";
  return s.str();
}

std::string GlobalGainResult::fullReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "Largest local gain of the infinite-dwell map over the domain (K_s^{-1/2}-weighted norm)\n";
  s << "  estimate L = " << estimate << " at q = [";
  for (int i = 0; i < argmax.size(); ++i) s << (i ? ", " : "") << argmax[i];
  s << "] (" << evaluations << " evaluations, " << seconds << " s): ESTIMATED (a lower bound on the sup); ";
  if (!defined_everywhere)
    s << "G(q) + K_s is not positive definite there: rest points need not be unique, no global contraction\n";
  else
    s << (estimate < 1.0 ? "below 1: the map is estimated to contract globally\n"
                         : "not below 1: no global contraction in this norm\n");
  s << "  series bound a/(1 − a), a = α/λ_min(K_s) = " << alpha << "/" << series_stiffness_min << " = "
    << series_ratio << ": " << series_bound << " (PROVEN"
    << (series_bound < 1.0 ? ": global contraction)" : "; proves nothing unless λ_min(K_s) > 2α)");
  return s.str();
}

}  // namespace ejtune
