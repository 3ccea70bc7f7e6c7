#include "analysis/static_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "analysis/simulation_result.hpp"  // toJsonArray
#include "model/text_format.hpp"

namespace ejtune {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// K_s per joint into bounded storage (no allocation): k (k_P/β)/(k + k_P/β).
void seriesStiffnessInto(const Eigen::VectorXd& stiffness, const IterativeGains& gains, VecN& ks) {
  for (int i = 0; i < ks.size(); ++i) {
    const double kp_prime = gains.kp[i] / gains.beta;
    ks[i] = stiffness[i] * kp_prime / (stiffness[i] + kp_prime);
  }
}

// The map's eigenvalue μ/(1 + μ) for an eigenvalue μ of K_s^{-1/2} G K_s^{-1/2}.
double mapEigenvalue(double mu) { return 1.0 + mu == 0.0 ? kInf : mu / (1.0 + mu); }

// Eigenvalues μ of G̃ = K_s^{-1/2} G(q) K_s^{-1/2}, ascending.
VecN scaledGravityEigenvalues(const RigidBodyModel& model, const VecN& ks, const ConstVecRef& q) {
  const int n = static_cast<int>(ks.size());
  MatN G(n, n);
  model.gravityJacobian(q, G);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) G(i, j) /= std::sqrt(ks[i] * ks[j]);
  Eigen::SelfAdjointEigenSolver<MatN> solver(G, Eigen::EigenvaluesOnly);
  return solver.eigenvalues();
}

double minEigenvalue(const MatN& symmetric) {
  Eigen::SelfAdjointEigenSolver<MatN> solver(symmetric, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()[0];
}

// W(q) = U(q) + ½ (q − r)ᵀ K_s (q − r), its gradient and Hessian (see the header).
class IterationPotential {
 public:
  IterationPotential(const RigidBodyModel& model, const VecN& ks, const VecN& r)
      : model_(model), ks_(ks), r_(r) {}
  double value(const VecN& q) const {
    const VecN d = q - r_;
    return model_.potential(q) + 0.5 * d.dot(ks_.cwiseProduct(d));
  }
  void gradient(const VecN& q, VecN& grad) const {
    model_.gravity(q, grad);
    grad += ks_.cwiseProduct(q - r_);
  }
  void hessian(const VecN& q, MatN& H) const {
    model_.gravityJacobian(q, H);
    H.diagonal() += ks_;
  }
  const VecN& ks() const { return ks_; }

 private:
  const RigidBodyModel& model_;
  const VecN& ks_;
  const VecN& r_;
};

struct NewtonOutcome {
  VecN q;
  bool converged = false;
  int steps = 0;
};

// Newton's method on ∇W = 0 with a backtracking line search on W, so that it descends to a local
// minimum (a stable rest point) from the start. Where ∇²W is indefinite, the step uses |λ| of the
// Hessian (still a descent direction); at a saddle it leaves along the most negative curvature.
NewtonOutcome minimizePotential(const IterationPotential& W, VecN q, const EquilibriumOptions& o) {
  const int n = static_cast<int>(q.size());
  VecN grad(n), dq(n), trial(n), trial_grad(n);
  MatN H(n, n);
  const double curvature_floor = 1e-6 * (1.0 + W.ks().maxCoeff());
  for (int step = 1; step <= o.max_newton_steps; ++step) {
    W.gradient(q, grad);
    W.hessian(q, H);
    Eigen::LLT<MatN> llt(H);
    const bool definite = llt.info() == Eigen::Success;  // Cholesky exists ⇔ ∇²W ≻ 0
    if (definite) {
      dq = -llt.solve(grad);
    } else {
      Eigen::SelfAdjointEigenSolver<MatN> solver(H);
      const VecN curvature = solver.eigenvalues().cwiseAbs().cwiseMax(curvature_floor);
      dq = -solver.eigenvectors() * (solver.eigenvectors().transpose() * grad).cwiseQuotient(curvature);
      if (dq.lpNorm<Eigen::Infinity>() < 1e-8) dq = 0.1 * o.max_step * solver.eigenvectors().col(0);
    }
    double length = dq.lpNorm<Eigen::Infinity>();
    if (length > o.max_step) {
      dq *= o.max_step / length;
      length = o.max_step;
    }
    if (definite && length <= o.step_tolerance) return {q + dq, true, step};

    const double w0 = W.value(q), slope = grad.dot(dq), grad0 = grad.lpNorm<Eigen::Infinity>();
    double t = 1.0;
    bool accepted = false;
    for (int k = 0; k < 60 && !accepted; ++k, t *= 0.5) {
      trial = q + t * dq;
      accepted = W.value(trial) <= w0 + 1e-4 * t * slope;
      // Close to the solution W's decrease drowns in rounding; the gradient still shows progress.
      if (!accepted && definite && k == 0) {
        W.gradient(trial, trial_grad);
        accepted = trial_grad.lpNorm<Eigen::Infinity>() < 0.5 * grad0;
      }
    }
    if (!accepted) return {q, definite && length <= 1e3 * o.step_tolerance, step};
    q = trial;
  }
  return {q, false, o.max_newton_steps};
}

// Uniform in [0, 1) from a 64-bit Mersenne Twister: the same numbers on every platform.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Whether iteration `now` repeats `before` to rounding (θ_d and u moved by a few ulps of their
// size) with the error at the rounding floor: the sequence sits at its fixed point, and every
// further iteration would repeat this one (issue 25: --tol 1e-300 asked for 10^9 of them).
bool repeatsToRounding(const StaticIteration& before, const StaticIteration& now, double error_inf,
                       const Eigen::VectorXd& q_desired) {
  const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const double scale = std::max({1.0, a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()});
    return (a - b).lpNorm<Eigen::Infinity>() <= 64.0 * std::numeric_limits<double>::epsilon() * scale;
  };
  const double floor = 1e-9 * std::max(1.0, q_desired.lpNorm<Eigen::Infinity>());
  return error_inf <= floor && same(before.theta_d, now.theta_d) && same(before.u, now.u);
}

// Whether the sequence ends at its last iteration (its error ‖q_d − q_i‖∞ given), and why.
bool endsHere(StaticSequence& s, double err_inf, const StaticMapOptions& options) {
  const int i = static_cast<int>(s.iterations.size());
  if (!s.iterations.back().equilibrium.converged) {
    s.stop_reason = "Newton did not converge at iteration " + std::to_string(i);
  } else if (err_inf <= options.tolerance) {
    s.converged = true;
    s.iterations_to_tolerance = i;
    s.stop_reason = "tolerance reached";
  } else if (!(err_inf <= options.divergence_error)) {
    s.diverged = true;
    s.stop_reason = "diverged (error beyond " + std::to_string(options.divergence_error) + " rad)";
  } else if (options.stop_at_fixed_point && i > 1 && repeatsToRounding(s.iterations[i - 2], s.iterations[i - 1], err_inf, s.q_desired)) {
    s.stop_reason = "at its fixed point to rounding from iteration " + std::to_string(i) + " on (error " +
                    formatNumber(err_inf, 3) +
                    " rad): the tolerance is below what double precision reaches, further iterations repeat this one";
  } else {
    return false;
  }
  return true;
}

}  // namespace

Eigen::VectorXd seriesStiffness(const Eigen::VectorXd& stiffness, const IterativeGains& gains) {
  VecN ks(stiffness.size());
  seriesStiffnessInto(stiffness, gains, ks);
  return ks;
}

IterationEquilibrium solveIterationEquilibrium(const Arm& arm, const IterativeGains& gains,
                                               const Eigen::VectorXd& theta_ref,
                                               const Eigen::VectorXd& u_prev,
                                               const Eigen::VectorXd& q_guess, double alpha,
                                               const EquilibriumOptions& options) {
  const int n = arm.dof();
  const RigidBodyModel& model = *arm.rigid;
  const Eigen::VectorXd& K = arm.drives.stiffness;
  VecN ks(n), r(n);
  seriesStiffnessInto(K, gains, ks);
  for (int i = 0; i < n; ++i) r[i] = theta_ref[i] + u_prev[i] * gains.beta / gains.kp[i];  // θ_ref + K_P'⁻¹u
  const IterationPotential W(model, ks, r);

  const NewtonOutcome best = minimizePotential(W, q_guess, options);
  IterationEquilibrium e;
  e.q = best.q;
  e.converged = best.converged;
  e.newton_steps = best.steps;
  VecN g(n);
  model.gravity(e.q, g);
  e.theta = e.q + g.cwiseQuotient(K);
  const Eigen::VectorXd kp_prime = gains.kp / gains.beta;
  e.residual = (g + kp_prime.cwiseProduct(e.theta - theta_ref) - u_prev).lpNorm<Eigen::Infinity>();
  MatN H(n, n);
  W.hessian(e.q, H);
  e.hessian_min_eigenvalue = minEigenvalue(H);
  e.stable = e.hessian_min_eigenvalue > 0.0;
  e.unique_proven = std::isfinite(alpha) && ks.minCoeff() > alpha;

  if (!e.unique_proven && options.uniqueness_starts > 0) {
    // Every rest point has K_s(q − r) = −g(q), and along each revolute coordinate g has zero mean
    // over a period, so |g_j| ≤ απ and |q_j − r_j| ≤ απ/k_s,j: search that box (capped at ±4π).
    VecN half_width(n);
    for (int i = 0; i < n; ++i)
      half_width[i] = std::isfinite(alpha) ? std::clamp(alpha * M_PI / ks[i], M_PI, 4.0 * M_PI) : 2.0 * M_PI;
    std::mt19937_64 rng(options.seed);
    VecN start(n);
    for (int k = 0; k < options.uniqueness_starts && !e.other_found; ++k) {
      for (int i = 0; i < n; ++i) start[i] = r[i] + half_width[i] * (2.0 * uniform01(rng) - 1.0);
      const NewtonOutcome other = minimizePotential(W, start, options);
      if (!other.converged || (other.q - best.q).lpNorm<Eigen::Infinity>() <= 1e-6) continue;
      W.hessian(other.q, H);
      if (minEigenvalue(H) > 0.0) {
        e.other_found = true;
        e.other_q = other.q;
      }
    }
  }
  return e;
}

StaticSequence iterateStaticMap(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q0,
                                const Eigen::VectorXd& q_desired, double alpha,
                                const StaticMapOptions& options) {
  const int n = arm.dof();
  StaticSequence s;
  s.q0 = q0;
  s.q_desired = q_desired;
  s.tolerance = options.tolerance;
  const Eigen::VectorXd kp_prime = gains.kp / gains.beta;
  Eigen::VectorXd u = Eigen::VectorXd::Zero(n);  // u_0 = 0
  Eigen::VectorXd theta_d = q_desired;           // θ_{d,0} = q_d
  Eigen::VectorXd guess = q0;
  s.all_stable = s.all_unique_proven = true;
  s.stop_reason = "iteration limit (" + std::to_string(options.max_iterations) + ")";
  EquilibriumOptions eq_options = options.equilibrium;
  for (int i = 1; i <= options.max_iterations; ++i) {
    eq_options.seed = options.equilibrium.seed + static_cast<std::uint64_t>(i);
    StaticIteration it;
    it.index = i;
    it.equilibrium = solveIterationEquilibrium(arm, gains, theta_d, u, guess, alpha, eq_options);
    it.q = it.equilibrium.q;
    it.theta = it.equilibrium.theta;
    it.u = u + kp_prime.cwiseProduct(theta_d - it.theta);  // u_i = K_P'(θ_{d,i−1} − θ_i) + u_{i−1}
    it.theta_d = it.theta + (q_desired - it.q);            // θ_{d,i} = θ_i + q_d − q_i
    it.error = (q_desired - it.q).norm();
    s.all_stable = s.all_stable && it.equilibrium.stable;
    s.all_unique_proven = s.all_unique_proven && it.equilibrium.unique_proven;
    s.other_equilibrium_found = s.other_equilibrium_found || it.equilibrium.other_found;
    const double err_inf = (q_desired - it.q).lpNorm<Eigen::Infinity>();
    s.iterations.push_back(std::move(it));
    if (endsHere(s, err_inf, options)) break;
    const StaticIteration& last = s.iterations.back();
    u = last.u;
    theta_d = last.theta_d;
    guess = last.q;
  }
  const size_t m = s.iterations.size();
  if (m >= 2 && s.iterations[m - 2].error > 0.0)
    s.observed_ratio = s.iterations[m - 1].error / s.iterations[m - 2].error;

  const MapSpectrum spectrum = mapSpectrum(*arm.rigid, seriesStiffness(arm.drives.stiffness, gains), q_desired);
  s.rho_local = spectrum.spectral_radius;
  s.jacobian_eigenvalues = spectrum.eigenvalues;
  s.fixed_point_stable = spectrum.hessian_min_eigenvalue > 0.0;
  return s;
}

MapSpectrum mapSpectrum(const RigidBodyModel& model, const Eigen::VectorXd& series_stiffness,
                        const Eigen::VectorXd& q) {
  const int n = static_cast<int>(series_stiffness.size());
  const VecN ks = series_stiffness;
  const VecN mu = scaledGravityEigenvalues(model, ks, q);
  MapSpectrum out;
  out.eigenvalues.resize(n);
  for (int i = 0; i < n; ++i) {
    out.eigenvalues[i] = mapEigenvalue(mu[i]);
    out.spectral_radius = std::max(out.spectral_radius, std::abs(out.eigenvalues[i]));
  }
  MatN H(n, n);
  model.gravityJacobian(q, H);
  H.diagonal() += ks;
  out.hessian_min_eigenvalue = minEigenvalue(H);
  return out;
}

double rhoLocal(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q_desired) {
  VecN ks(arm.dof());
  seriesStiffnessInto(arm.drives.stiffness, gains, ks);
  const VecN mu = scaledGravityEigenvalues(*arm.rigid, ks, q_desired);
  double rho = 0.0;
  for (int i = 0; i < mu.size(); ++i) rho = std::max(rho, std::abs(mapEigenvalue(mu[i])));
  return rho;
}

Eigen::MatrixXd mapJacobian(const Arm& arm, const IterativeGains& gains, const Eigen::VectorXd& q_desired) {
  const int n = arm.dof();
  Eigen::MatrixXd G(n, n);
  arm.rigid->gravityJacobian(q_desired, G);
  Eigen::MatrixXd A = G;
  A.diagonal() += seriesStiffness(arm.drives.stiffness, gains);
  // J = G A⁻¹  ⇔  Jᵀ = A⁻ᵀ Gᵀ = A⁻¹ G (both symmetric).
  return A.partialPivLu().solve(G).transpose();
}

nlohmann::json StaticSequence::toJson() const {
  nlohmann::json list = nlohmann::json::array();
  for (const StaticIteration& it : iterations) {
    const IterationEquilibrium& e = it.equilibrium;
    nlohmann::json j = {{"iteration", it.index},
                        {"q", toJsonArray(it.q)},
                        {"theta", toJsonArray(it.theta)},
                        {"u", toJsonArray(it.u)},
                        {"theta_d", toJsonArray(it.theta_d)},
                        {"error", it.error},
                        {"converged", e.converged},
                        {"newton_steps", e.newton_steps},
                        {"residual", e.residual},
                        {"hessian_min_eigenvalue", e.hessian_min_eigenvalue},
                        {"stable", e.stable},
                        {"unique_proven", e.unique_proven},
                        {"other_found", e.other_found}};
    if (e.other_found) j["other_q"] = toJsonArray(e.other_q);
    list.push_back(j);
  }
  nlohmann::json j;
  j["rho_local"] = std::isfinite(rho_local) ? nlohmann::json(rho_local) : nlohmann::json();
  j["rho_local_proven"] = false;  // exact local rate at q_d, no global guarantee
  j["jacobian_eigenvalues"] = toJsonArray(jacobian_eigenvalues);
  j["fixed_point_stable"] = fixed_point_stable;
  j["iterations"] = list;
  j["q0"] = toJsonArray(q0);
  j["q_desired"] = toJsonArray(q_desired);
  j["tolerance"] = tolerance;
  j["converged"] = converged;
  j["iterations_to_tolerance"] = iterations_to_tolerance ? nlohmann::json(*iterations_to_tolerance) : nlohmann::json();
  j["diverged"] = diverged;
  j["stop_reason"] = stop_reason;
  j["observed_ratio"] = observed_ratio ? nlohmann::json(*observed_ratio) : nlohmann::json();
  j["all_stable"] = all_stable;
  j["all_unique_proven"] = all_unique_proven;
  j["other_equilibrium_found"] = other_equilibrium_found;
  return j;
}

std::string StaticSequence::briefReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "infinite-dwell map: ρ_local = " << rho_local << ", ";
  if (converged)
    s << "‖q_d − q_i‖∞ ≤ " << tolerance << " after " << *iterations_to_tolerance << " iterations";
  else
    s << stop_reason << " after " << iterations.size() << " iterations";
  if (!iterations.empty()) s << " (last error " << iterations.back().error << " rad)";
  return s.str();
}

std::string StaticSequence::fullReport() const {
  std::ostringstream s;
  s.precision(6);
  s << "Infinite-dwell iteration map (SPEC §4), every iteration at its true rest point, q_d = [";
  for (int i = 0; i < q_desired.size(); ++i) s << (i ? ", " : "") << q_desired[i];
  s << "], first Newton start q_0 = [";
  for (int i = 0; i < q0.size(); ++i) s << (i ? ", " : "") << q0[i];
  s << "]\n";
  s << "  ρ_local = " << rho_local << " (exact asymptotic error ratio at q_d; local, not a proof of global"
    << " convergence); J eigenvalues:";
  for (int i = 0; i < jacobian_eigenvalues.size(); ++i) s << " " << jacobian_eigenvalues[i];
  s << "\n  fixed point q_d " << (fixed_point_stable ? "is" : "is NOT") << " a stable rest point (G + K_s "
    << (fixed_point_stable ? "positive definite" : "indefinite") << ")\n";
  s << "  i  error[rad]    ratio    newton  stable  unique\n";
  double previous = NAN;
  for (const StaticIteration& it : iterations) {
    const IterationEquilibrium& e = it.equilibrium;
    char line[160];
    std::snprintf(line, sizeof line, "  %-2d %-12.6g  %-7.4g  %-6d  %-6s  %s\n", it.index, it.error,
                  std::isnan(previous) || previous == 0.0 ? NAN : it.error / previous, e.newton_steps,
                  e.stable ? "yes" : "NO",
                  e.unique_proven ? "proven" : (e.other_found ? "NO (another rest point)" : "not proven (none found)"));
    s << line;
    previous = it.error;
  }
  s << "  " << (converged ? "converged" : "stopped") << ": " << stop_reason;
  if (!iterations.empty()) {
    const StaticIteration& last = iterations.back();
    s << "\n  learned u = [";
    for (int i = 0; i < last.u.size(); ++i) s << (i ? ", " : "") << last.u[i];
    s << "] Nm, θ_d = [";
    for (int i = 0; i < last.theta_d.size(); ++i) s << (i ? ", " : "") << last.theta_d[i];
    s << "] rad";
  }
  return s.str();
}

}  // namespace ejtune
