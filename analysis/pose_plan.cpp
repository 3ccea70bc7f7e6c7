// D-optimal rest poses by greedy selection and Fedorov exchange (analysis/pose_plan.hpp).
#include "analysis/pose_plan.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "analysis/linear_fit.hpp"
#include "analysis/payload_regressor.hpp"
#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

// One candidate's regressor rows, scaled: spring block j is [1, u_j(q)/scale_j], the payload block
// Y(q) with unit-scale columns. Scaling changes each block's log det by a constant only.
using MatP = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;  // payload block, P ≤ 4

struct Rows {
  Eigen::VectorXd u;  // scaled u_j
  MatP gram;          // YᵀY with Y's columns scaled (P × P)
};

// The candidates' rows and which blocks take part in the criterion.
struct Design {
  std::vector<Eigen::VectorXd> poses;
  std::vector<Rows> rows;
  std::vector<bool> spring_active;
  bool payload_active = false;
  std::vector<std::string> undeterminable;
};

Eigen::VectorXd gravityAt(const Arm& arm, const Eigen::VectorXd& q) {
  Eigen::VectorXd g(arm.dof());
  arm.rigid->gravity(q, g);
  return g;
}

}  // namespace

Arm plannedPlant(const Arm& arm) {
  PlantParameters p = PlantParameters::nominal(arm.dof());
  if (arm.uncertainty.payload) p.payload_mass = 0.5 * (arm.uncertainty.payload->mass_lower + arm.uncertainty.payload->mass_upper);
  return plantFor(arm, p);
}

namespace {

std::vector<Eigen::VectorXd> drawPoses(const Arm& arm, int count, std::mt19937_64& rng) {
  const int n = arm.dof();
  const Eigen::VectorXd lo = arm.limits ? arm.limits->lower : Eigen::VectorXd::Constant(n, -M_PI);
  const Eigen::VectorXd hi = arm.limits ? arm.limits->upper : Eigen::VectorXd::Constant(n, M_PI);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::VectorXd> poses;
  for (int c = 0; c < count; ++c) {
    Eigen::VectorXd q(n);
    for (int j = 0; j < n; ++j) q[j] = lo[j] + (hi[j] - lo[j]) * unit(rng);
    poses.push_back(q);
  }
  return poses;
}

// A joint whose torque does not vary over the candidates carries no information on its K.
void activateSprings(const Eigen::MatrixXd& torques, Design& d, Eigen::VectorXd& scale) {
  const int n = static_cast<int>(torques.cols());
  const double largest = std::max(1.0, torques.cwiseAbs().maxCoeff());
  scale.resize(n);
  for (int j = 0; j < n; ++j) {
    const double spread = torques.col(j).maxCoeff() - torques.col(j).minCoeff();
    d.spring_active.push_back(spread > 1e-9 * largest);
    scale[j] = d.spring_active.back() ? spread : 1.0;
    if (!d.spring_active.back()) d.undeterminable.push_back("K" + std::to_string(j + 1));
  }
}

Design buildDesign(const Arm& arm, const PosePlanOptions& o) {
  std::mt19937_64 rng(o.seed);
  Design d;
  d.poses = drawPoses(arm, o.candidates, rng);
  const Arm loaded = plannedPlant(arm);
  const PayloadRegressor regressor(arm);
  const int n = arm.dof(), C = o.candidates, P = regressor.parameters();
  Eigen::MatrixXd torques(C, n), stacked(C * n, P);
  for (int c = 0; c < C; ++c) {
    torques.row(c) = gravityAt(loaded, d.poses[c]).transpose();
    stacked.middleRows(c * n, n) = regressor.columns(d.poses[c]);
  }
  Eigen::VectorXd scale;
  activateSprings(torques, d, scale);
  const Eigen::VectorXd column_scale = (stacked.colwise().norm() / std::sqrt(double(C))).transpose();
  if (o.payload) {
    const LinearFit probe = fitLinear(stacked, Eigen::VectorXd::Zero(C * n));
    d.payload_active = probe.rank == P;
    if (!d.payload_active) d.undeterminable.push_back("payload");
  }
  for (int c = 0; c < C; ++c) {
    Rows r;
    r.u = torques.row(c).transpose().cwiseQuotient(scale);
    const Eigen::MatrixXd Y = stacked.middleRows(c * n, n) * column_scale.cwiseMax(1e-300).cwiseInverse().asDiagonal();
    r.gram = Y.transpose() * Y;
    d.rows.push_back(std::move(r));
  }
  return d;
}

// The information matrices of a pose set, block by block.
struct Information {
  std::vector<Eigen::Matrix2d> springs;
  MatP payload;
};

Information emptyInformation(const Design& d, double ridge) {
  Information info;
  info.springs.assign(d.spring_active.size(), ridge * Eigen::Matrix2d::Identity());
  const long P = d.rows.front().gram.cols();
  info.payload = ridge * MatP::Identity(P, P);
  return info;
}

void addRows(Information& info, const Rows& r, double sign) {
  for (size_t j = 0; j < info.springs.size(); ++j) {
    const Eigen::Vector2d x(1.0, r.u[j]);
    info.springs[j] += sign * x * x.transpose();
  }
  info.payload += sign * r.gram;
}

double criterion(const Design& d, const Information& info) {
  double sum = 0.0;
  for (size_t j = 0; j < info.springs.size(); ++j)
    if (d.spring_active[j]) sum += std::log(std::max(info.springs[j].determinant(), 1e-300));
  if (d.payload_active) sum += std::log(std::max(info.payload.determinant(), 1e-300));
  return sum;
}

// Φ after swapping rows `out` (may be null) for `in`, without copying the information (the
// exchange's inner loop: poses × candidates evaluations per pass).
double swapped(const Design& d, const Information& info, const Rows* out, const Rows& in) {
  double sum = 0.0;
  for (size_t j = 0; j < info.springs.size(); ++j) {
    if (!d.spring_active[j]) continue;
    Eigen::Matrix2d A = info.springs[j];
    const Eigen::Vector2d x(1.0, in.u[j]);
    A += x * x.transpose();
    if (out) {
      const Eigen::Vector2d y(1.0, out->u[j]);
      A -= y * y.transpose();
    }
    sum += std::log(std::max(A.determinant(), 1e-300));
  }
  if (d.payload_active) {
    MatP B = info.payload + in.gram;
    if (out) B -= out->gram;
    sum += std::log(std::max(B.determinant(), 1e-300));
  }
  return sum;
}

// Greedy forward selection: each step adds the candidate that raises Φ most (with a small ridge
// so that Φ is finite before a block has enough rows).
std::vector<int> greedy(const Design& d, int count, double ridge) {
  Information info = emptyInformation(d, ridge);
  std::vector<int> chosen;
  std::vector<bool> used(d.rows.size(), false);
  while (static_cast<int>(chosen.size()) < count) {
    int best = -1;
    double best_value = -INFINITY;
    for (size_t c = 0; c < d.rows.size(); ++c)
      if (!used[c]) {
        const double v = swapped(d, info, nullptr, d.rows[c]);
        if (v > best_value) best_value = v, best = static_cast<int>(c);
      }
    used[best] = true;
    chosen.push_back(best);
    addRows(info, d.rows[best], +1.0);
  }
  return chosen;
}

// Fedorov exchange passes; returns the passes run and whether the budget ended them.
std::pair<int, bool> exchange(const Design& d, std::vector<int>& chosen, int max_passes) {
  Information info = emptyInformation(d, 0.0);
  for (int c : chosen) addRows(info, d.rows[c], +1.0);
  std::vector<bool> used(d.rows.size(), false);
  for (int c : chosen) used[c] = true;
  for (int pass = 1; pass <= max_passes; ++pass) {
    bool improved = false;
    for (size_t i = 0; i < chosen.size(); ++i) {
      const double now = criterion(d, info);
      int best = -1;
      double best_value = now + 1e-9 * std::max(1.0, std::abs(now));
      for (size_t c = 0; c < d.rows.size(); ++c)
        if (!used[c]) {
          const double v = swapped(d, info, &d.rows[chosen[i]], d.rows[c]);
          if (v > best_value) best_value = v, best = static_cast<int>(c);
        }
      if (best < 0) continue;
      addRows(info, d.rows[chosen[i]], -1.0);
      addRows(info, d.rows[best], +1.0);
      used[chosen[i]] = false, used[best] = true;
      chosen[i] = best;
      improved = true;
    }
    if (!improved) return {pass, false};
  }
  return {max_passes, true};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end(), [](double a, double b) { return std::isnan(b) ? !std::isnan(a) : a < b; });
  const double m = v[v.size() / 2];
  return m;  // NaN sorts last: the median is NaN only when most draws cannot determine it
}

ExpectedErrors medianOf(const std::vector<ExpectedErrors>& draws) {
  ExpectedErrors m = draws.front();
  auto entry = [&](auto get) {
    std::vector<double> v;
    for (const auto& e : draws) v.push_back(get(e));
    return median(v);
  };
  for (int j = 0; j < m.stiffness.size(); ++j) {
    m.stiffness[j] = entry([j](const ExpectedErrors& e) { return e.stiffness[j]; });
    m.offset[j] = entry([j](const ExpectedErrors& e) { return e.offset[j]; });
  }
  m.payload_mass = entry([](const ExpectedErrors& e) { return e.payload_mass; });
  for (int k = 0; k < m.payload_at.size(); ++k) m.payload_at[k] = entry([k](const ExpectedErrors& e) { return e.payload_at[k]; });
  return m;
}

}  // namespace

std::optional<OptionProblem> PosePlanOptions::problem() const {
  if (poses < 3) return OptionProblem{"poses", "plan", "must be at least 3 (two parameters per joint and the noise)"};
  if (poses > kMostPoses) return OptionProblem{"poses", "plan", "must be at most " + std::to_string(kMostPoses)};
  if (candidates < poses) return OptionProblem{"candidates", "candidates", "must be at least the number of poses"};
  if (candidates > kMostCandidates)
    return OptionProblem{"candidates", "candidates", "must be at most " + std::to_string(kMostCandidates)};
  if (max_passes < 1) return OptionProblem{"max_passes", "max-passes", "must be at least 1"};
  if (!(noise.encoder >= 0) || !std::isfinite(noise.encoder))
    return OptionProblem{"noise.encoder", "encoder-noise", "must be a finite non-negative number"};
  if (!(noise.torque > 0) || !std::isfinite(noise.torque))
    return OptionProblem{"noise.torque", "torque-noise", "must be a positive finite number"};
  if (noise.samples < 1) return OptionProblem{"noise.samples", "samples-per-pose", "must be at least 1"};
  return std::nullopt;
}

PosePlan planRestPoses(const Arm& arm, const PosePlanOptions& options) {
  options.validate();
  const Design design = buildDesign(arm, options);
  std::vector<int> chosen = greedy(design, options.poses, 1e-6);
  PosePlan plan;
  plan.arm = arm.name;
  plan.noise = options.noise;
  std::tie(plan.passes, plan.budget_hit) = exchange(design, chosen, options.max_passes);
  for (int c : chosen) plan.poses.push_back(design.poses[c]);
  Information info = emptyInformation(design, 0.0);
  for (int c : chosen) addRows(info, design.rows[c], +1.0);
  plan.criterion = criterion(design, info);
  plan.undeterminable = design.undeterminable;
  plan.expected = expectedErrors(arm, plan.poses, options.noise, options.payload);
  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<ExpectedErrors> draws;
  for (int k = 0; k < 20; ++k) draws.push_back(expectedErrors(arm, drawPoses(arm, options.poses, rng), options.noise, options.payload));
  plan.random_median = medianOf(draws);
  return plan;
}

}  // namespace ejtune
