#include "analysis/alpha_certified.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <queue>
#include <vector>

#include "analysis/alpha_optimization.hpp"

namespace ejtune {

double safeLargestEigenvalue(const MatN& S, double scale) {
  Eigen::SelfAdjointEigenSolver<MatN> solver(S, Eigen::EigenvaluesOnly);
  return solver.eigenvalues()[S.rows() - 1] + 1e-12 * scale;
}

int BoxBound::splitDimension(const ConstVecRef& lower, const ConstVecRef& upper) const {
  int widest;
  (upper - lower).maxCoeff(&widest);
  return widest;
}

namespace {

// Enclosure |H − C| ≤ R entrywise (RigidBodyModel::gravityJacobianEnclosure). Two bounds hold for
// every such H, and the smaller one is taken:
//  (1) ‖H‖₂ ≤ ‖ |C| + R ‖₂: for a nonnegative B ≥ |H| entrywise,
//      ‖H‖₂ = max xᵀHy (unit x, y) ≤ max |x|ᵀ|H||y| ≤ max |x|ᵀ B |y| = ‖B‖₂ (Perron–Frobenius).
//      Tight where the entries keep their signs, e.g. the whole torus of a planar arm (C = 0).
//  (2) ‖H‖₂ ≤ ‖C‖₂ + ‖R‖₂: H = C + E with |E| ≤ R, so ‖E‖₂ ≤ ‖R‖₂ by (1); tight for small boxes.
class EnclosureBoxBound final : public BoxBound {
 public:
  explicit EnclosureBoxBound(const RigidBodyModel& model) : model_(model), n_(model.dof()) {}

  double bound(const ConstVecRef& lower, const ConstVecRef& upper, VecRef candidate) const override {
    MatN C(n_, n_), R(n_, n_);
    model_.gravityJacobianEnclosure(lower, upper, C, R);
    // H is symmetric, so H_km lies in both entries' enclosures: C' = (C + Cᵀ)/2 with
    // R' = max(R, Rᵀ) + |C − Cᵀ|/2 is an enclosure too, and symmetric (the solver needs that).
    const MatN Cs = 0.5 * (C + C.transpose());
    const MatN Rs = R.cwiseMax(R.transpose()) + 0.5 * (C - C.transpose()).cwiseAbs();
    const MatN B = Cs.cwiseAbs() + Rs;
    const double bound_abs = safeLargestEigenvalue(B, B.norm());
    const double c_norm = std::max(safeLargestEigenvalue(Cs, Cs.norm()), safeLargestEigenvalue(-Cs, Cs.norm()));
    const double bound_sum = c_norm + safeLargestEigenvalue(Rs, Rs.norm());
    candidate = 0.5 * (lower + upper);
    return std::min(bound_abs, bound_sum);
  }

  const char* name() const override { return "enclosure"; }

  // The widest coordinate, weighted by how strongly it moves H (alpha_certified.hpp): bisect the
  // coordinate whose collapse to its midpoint shrinks the enclosure's radius most. A coordinate
  // H does not depend on (a first joint about the vertical, a last joint whose link has its
  // centre of mass on the axis) then never gets split, however wide. Falls back to the widest.
  int splitDimension(const ConstVecRef& lower, const ConstVecRef& upper) const override {
    MatN C(n_, n_), R(n_, n_);
    model_.gravityJacobianEnclosure(lower, upper, C, R);
    const double full = R.norm();
    VecN lo = lower, hi = upper;
    int best = -1;
    double best_gain = 0.0;
    for (int j = 0; j < n_; ++j) {
      lo[j] = hi[j] = 0.5 * (lower[j] + upper[j]);
      model_.gravityJacobianEnclosure(lo, hi, C, R);
      const double gain = full - R.norm();
      if (gain > best_gain) best_gain = gain, best = j;
      lo[j] = lower[j];
      hi[j] = upper[j];
    }
    return best >= 0 ? best : BoxBound::splitDimension(lower, upper);
  }

 private:
  const RigidBodyModel& model_;
  int n_;
};

// Open boxes: their corners in one pool (2N doubles per slot, slots reused), ordered by bound.
class OpenBoxes {
 public:
  explicit OpenBoxes(int n) : n_(n) {}
  void push(double bound, const VecN& lower, const VecN& upper) {
    int slot;
    if (!free_.empty()) {
      slot = free_.back();
      free_.pop_back();
    } else {
      slot = static_cast<int>(corners_.size() / (2 * n_));
      corners_.resize(corners_.size() + 2 * n_);
    }
    std::copy(lower.data(), lower.data() + n_, &corners_[2 * n_ * slot]);
    std::copy(upper.data(), upper.data() + n_, &corners_[2 * n_ * slot + n_]);
    heap_.push({bound, slot});
  }
  bool empty() const { return heap_.empty(); }
  long size() const { return static_cast<long>(heap_.size()); }
  double topBound() const { return heap_.top().bound; }
  size_t storedDoubles() const { return corners_.size(); }
  double pop(VecN& lower, VecN& upper) {
    const Entry e = heap_.top();
    heap_.pop();
    lower = Eigen::Map<const Eigen::VectorXd>(&corners_[2 * n_ * e.slot], n_);
    upper = Eigen::Map<const Eigen::VectorXd>(&corners_[2 * n_ * e.slot + n_], n_);
    free_.push_back(e.slot);
    return e.bound;
  }

 private:
  struct Entry {
    double bound;
    int slot;
    bool operator<(const Entry& o) const { return bound < o.bound; }
  };
  int n_;
  std::vector<double> corners_;
  std::vector<int> free_;
  std::priority_queue<Entry> heap_;
};

// 16 M doubles (128 MB) of open boxes at most: the machine is shared.
constexpr size_t kMaxStoredDoubles = size_t{1} << 24;
constexpr int kMaxPolishes = 64;

}  // namespace

std::unique_ptr<BoxBound> makeEnclosureBoxBound(const RigidBodyModel& model, const AlphaDomain& domain) {
  const int n = model.dof();
  MatN C(n, n), R(n, n);
  if (!model.gravityJacobianEnclosure(domain.lower, domain.upper, C, R)) return nullptr;
  return std::make_unique<EnclosureBoxBound>(model);
}

CertifiedOutcome certifyAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                              const BoxBound& box_bound, const AlphaPoint& start,
                              const CertifiedBudget& budget) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const long evaluations_before = objective.evaluations();
  const int n = domain.dof();
  CertifiedOutcome out;
  out.best = start.q.size() == n ? start : AlphaPoint{objective.value(domain.center()), domain.center()};

  // A point better than the lower bound by more than the gap sits on a hill not climbed yet.
  const auto consider = [&](const VecN& q) {
    if (!objective.mayExceed(q, out.best.value)) return;
    const double value = objective.value(q);
    if (value <= out.best.value) return;
    const bool polish = value > out.best.value * (1.0 + budget.relative_gap) && out.polishes < kMaxPolishes;
    out.best = {value, q};
    if (polish) {
      ++out.polishes;
      const AlphaPoint p = polishAlpha(objective, domain, q);
      if (p.value > out.best.value) out.best = p;
    }
  };

  OpenBoxes open(n);
  VecN lower = domain.lower, upper = domain.upper, candidate(n), center(n);
  out.root_bound = box_bound.bound(lower, upper, candidate);
  out.boxes = 1;
  consider(candidate);
  open.push(out.root_bound, lower, upper);
  double settled = 0.0;  // largest bound of boxes too narrow to split: still part of the upper bound
  double next_report = 1.0;
  long iteration = 0;
  for (;;) {
    out.upper = std::max({open.empty() ? 0.0 : open.topBound(), settled, out.best.value});
    // (α = 0, e.g. one link with its centre of mass on the joint: nothing to close.)
    if (out.upper - out.best.value <= budget.relative_gap * out.best.value || out.upper <= 1e-300) {
      out.stop_reason = "gap reached";
      break;
    }
    if (out.boxes >= budget.max_boxes) {
      out.stop_reason = "budget (boxes)";
      break;
    }
    if (open.storedDoubles() >= kMaxStoredDoubles) {
      out.stop_reason = "budget (memory)";
      break;
    }
    if ((++iteration & 31) == 0) {
      const double t = elapsed();
      if (t >= budget.max_seconds) {
        out.stop_reason = "budget (time)";
        break;
      }
      if (budget.cancel != nullptr && budget.cancel->load()) {
        out.stop_reason = "interrupted";
        break;
      }
      if (budget.progress && t >= next_report) {
        budget.progress(formatLine("alpha: certified: %.0f s, %ld boxes (%ld open), [%.10g, %.10g], gap %.2e",
                                   t, out.boxes, open.size(), out.best.value, out.upper,
                                   (out.upper - out.best.value) / out.best.value));
        next_report = t + 1.0;
      }
    }
    const double parent_bound = open.pop(lower, upper);
    const int d = box_bound.splitDimension(lower, upper);
    const double mid = 0.5 * (lower[d] + upper[d]);
    if (!(mid > lower[d] && mid < upper[d])) {
      settled = std::max(settled, parent_bound);
      continue;
    }
    for (int half = 0; half < 2; ++half) {
      VecN child_lower = lower, child_upper = upper;
      (half == 0 ? child_upper : child_lower)[d] = mid;
      // A child's bound cannot exceed what holds on the parent.
      const double b = std::min(parent_bound, box_bound.bound(child_lower, child_upper, candidate));
      ++out.boxes;
      consider(candidate);
      center = 0.5 * (child_lower + child_upper);
      consider(center);
      if (b > out.best.value) open.push(b, child_lower, child_upper);
    }
    out.peak_open_boxes = std::max(out.peak_open_boxes, open.size());
  }
  out.evaluations = objective.evaluations() - evaluations_before;
  out.seconds = elapsed();
  return out;
}

}  // namespace ejtune
