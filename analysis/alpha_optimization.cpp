#include "analysis/alpha_optimization.hpp"

#include <chrono>
#include <cmath>
#include <nlopt.hpp>
#include <numbers>

namespace ejtune {

namespace {

// NLopt's callback: f and its gradient, remembering the best point it was shown (so a search that
// ends in an error or on roundoff still yields its best evaluation).
struct Tracker {
  const AlphaObjective& objective;
  AlphaPoint best;
};

double trackedObjective(unsigned n, const double* x, double* grad, void* data) {
  auto& t = *static_cast<Tracker*>(data);
  const Eigen::Map<const Eigen::VectorXd> q(x, n);
  double value;
  if (grad) {
    Eigen::VectorXd g(n);
    value = t.objective.valueAndGradient(q, g);
    std::copy(g.data(), g.data() + n, grad);
  } else {
    value = t.objective.value(q);
  }
  if (value > t.best.value) t.best = {value, q};
  return value;
}

void run(nlopt::opt& opt, Tracker& tracker, const Eigen::VectorXd& q0) {
  std::vector<double> x(q0.data(), q0.data() + q0.size());
  double value = 0.0;
  opt.set_max_objective(trackedObjective, &tracker);
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // roundoff_limited and friends: the tracker holds the best evaluated point.
  }
}

// Local searches stay within one period of q0 on the torus, inside the box otherwise.
void localBounds(const AlphaDomain& domain, const Eigen::VectorXd& q0, nlopt::opt& opt) {
  const int n = domain.dof();
  std::vector<double> lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = domain.torus ? q0[i] - std::numbers::pi : domain.lower[i];
    hi[i] = domain.torus ? q0[i] + std::numbers::pi : domain.upper[i];
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
}

}  // namespace

AlphaPoint polishAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                       const Eigen::VectorXd& q0) {
  const int n = domain.dof();
  Tracker tracker{objective, {objective.value(q0), q0}};
  nlopt::opt lbfgs(nlopt::LD_LBFGS, n);
  localBounds(domain, q0, lbfgs);
  lbfgs.set_ftol_rel(1e-15);
  lbfgs.set_xtol_rel(1e-13);
  lbfgs.set_maxeval(300);
  run(lbfgs, tracker, q0);
  // BOBYQA from L-BFGS's best: it converges where the gradient is not defined (two eigenvalues
  // of equal modulus), which gradient methods stall at.
  const Eigen::VectorXd q1 = tracker.best.q;
  nlopt::opt bobyqa(nlopt::LN_BOBYQA, n);
  localBounds(domain, q1, bobyqa);
  bobyqa.set_initial_step(1e-3);
  bobyqa.set_ftol_rel(1e-15);
  bobyqa.set_xtol_rel(1e-13);
  bobyqa.set_maxeval(100 + 40 * n);
  if (n >= 2) run(bobyqa, tracker, q1);  // BOBYQA needs at least two variables
  tracker.best.q = domain.normalize(tracker.best.q);
  return tracker.best;
}

OptimizationOutcome optimizeAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                                  const std::vector<AlphaPoint>& starts, long global_evaluations) {
  const auto start = std::chrono::steady_clock::now();
  const long before = objective.evaluations();
  const int n = domain.dof();
  OptimizationOutcome out;
  std::vector<Eigen::VectorXd> from;
  for (const auto& s : starts) from.push_back(s.q);
  if (global_evaluations > 0) {
    Tracker tracker{objective, {objective.value(domain.center()), domain.center()}};
    nlopt::opt direct(nlopt::GN_DIRECT_L, n);
    direct.set_lower_bounds(std::vector<double>(domain.lower.data(), domain.lower.data() + n));
    direct.set_upper_bounds(std::vector<double>(domain.upper.data(), domain.upper.data() + n));
    direct.set_maxeval(static_cast<int>(global_evaluations));
    run(direct, tracker, domain.center());
    out.global = tracker.best;
    from.push_back(out.global.q);
  }
  for (const auto& q0 : from) {
    const AlphaPoint p = polishAlpha(objective, domain, q0);
    ++out.polishes;
    if (p.value > out.best.value) out.best = p;
  }
  for (const auto& s : starts)
    if (s.value > out.best.value) out.best = s;
  out.evaluations = objective.evaluations() - before;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace ejtune
