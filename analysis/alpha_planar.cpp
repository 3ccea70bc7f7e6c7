#include "analysis/alpha_planar.hpp"

#include "analysis/alpha_structure.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>

namespace ejtune {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

class PlanarBoxBound final : public BoxBound {
 public:
  explicit PlanarBoxBound(const PlanarArm& arm) : arm_(arm), n_(arm.dof()) {
    const Eigen::VectorXd& gA = arm.gravitySineMoments();
    const Eigen::VectorXd& gC = arm.gravityCosineMoments();
    crest_.resize(n_);
    amplitude_.resize(n_);
    weight_.resize(n_);
    for (int j = 0; j < n_; ++j) {
      amplitude_[j] = std::hypot(gA[j], gC[j]);
      crest_[j] = 0.5 * std::numbers::pi - std::atan2(gC[j], gA[j]);  // s_j = +R_j there
    }
    // q_l moves φ_j for j ≥ l, so ‖∂H/∂q_l‖₂ ≤ Σ_{j≥l} R_j ‖P_j‖₂ = Σ_{j≥l} R_j (j + 1), 0-based.
    double tail = 0.0;
    for (int l = n_ - 1; l >= 0; --l) weight_[l] = (tail += amplitude_[l] * (l + 1));
  }

  double bound(const ConstVecRef& lower, const ConstVecRef& upper, VecRef candidate) const override {
    VecN s_lower(n_), s_upper(n_);
    arm_.gravityTermBounds(lower, upper, s_lower, s_upper);
    // λ_max(S) ≤ λ_max(S(s̄)), i.e. −λ_min(H); λ_max(−S) ≤ λ_max(−S(s̲)), i.e. λ_max(H).
    const double crest_side = certifiedStructureBound(s_upper);
    const double trough_side = certifiedStructureBound(-s_lower);
    chooseCandidate(lower, upper, crest_side >= trough_side ? 1.0 : -1.0, candidate);
    const double interval_bound = std::max({crest_side, trough_side, 0.0});
    if (n_ > kMaxTaylorDof) return interval_bound;
    const VecN& curvature = crest_side >= trough_side ? VecN(-s_lower) : VecN(s_upper);
    if (remainderWeight(lower, upper, curvature) > kTaylorReach * interval_bound) return interval_bound;
    return std::min(interval_bound, taylorBound(lower, upper, s_lower, s_upper, interval_bound));
  }

  int splitDimension(const ConstVecRef& lower, const ConstVecRef& upper) const override {
    int best = 0;
    double widest = -1.0;
    for (int l = 0; l < n_; ++l) {
      const double w = (upper[l] - lower[l]) * weight_[l];
      if (w > widest) widest = w, best = l;
    }
    return best;
  }

  const char* name() const override { return "planar structure"; }

 private:
  // Joint by joint: given φ_{j−1}, φ_j can be anything in [φ_{j−1} + lower_j, φ_{j−1} + upper_j];
  // take the crest (side +1) or trough (side −1) of s_j there if it is inside, else the better end.
  void chooseCandidate(const ConstVecRef& lower, const ConstVecRef& upper, double side,
                       VecRef q) const {
    const Eigen::VectorXd& gA = arm_.gravitySineMoments();
    const Eigen::VectorXd& gC = arm_.gravityCosineMoments();
    double phi = 0.0;
    for (int j = 0; j < n_; ++j) {
      const double a = phi + lower[j], b = phi + upper[j];
      const double peak = side > 0 ? crest_[j] : crest_[j] - std::numbers::pi;
      const double inside = peak + kTwoPi * std::ceil((a - peak) / kTwoPi);
      double target;
      if (amplitude_[j] == 0.0) {
        target = 0.5 * (a + b);
      } else if (inside <= b) {
        target = inside;
      } else {
        const double sa = gA[j] * std::sin(a) + gC[j] * std::cos(a);
        const double sb = gA[j] * std::sin(b) + gC[j] * std::cos(b);
        target = side * sa >= side * sb ? a : b;
      }
      q[j] = std::clamp(target - phi, lower[j], upper[j]);
      phi += q[j];
    }
  }

  // The interval bound above is first order: the q-box's φ_j are coupled (a parallelepiped), the
  // s-box treats them as free, and the slack grows with the box width w. For small boxes a
  // second-order bound is tighter. Around the box centre c (φ_c = its absolute angles),
  //     s_j(φ) = s_j(φ_c) + s'_j(φ_c) Δφ_j + r_j,   r_j = −s_j(ξ) Δφ_j² / 2   (s''_j = −s_j),
  // ξ between φ_c and φ, so s_j(ξ) ∈ [s̲_j, s̄_j] (the box's own term bounds), Δφ_j = Σ_{l≤j} Δq_l,
  // |Δφ_j| ≤ h_j = Σ_{l≤j} w_l/2. Hence r_j ≤ ρ⁺_j = max(0, −s̲_j) h_j²/2 and
  // −r_j ≤ ρ⁻_j = max(0, s̄_j) h_j²/2: near a crest of s_j (s̲_j > 0) the crest side has no
  // remainder at all, as s_j is concave there. With S monotone,
  //     λ_max(S(s(q))) ≤ λ_max(S(s_lin(Δq) + ρ⁺)),   λ_max(−S(s(q))) ≤ λ_max(S(ρ⁻ − s_lin(Δq))),
  // and both right sides are convex in Δq (λ_max of an affine matrix function), so their maxima
  // over the box are at its 2^N corners. The slack is O(w²). Each corner costs one O(N) pivot
  // test against the largest bound so far, and an eigenvalue only when it is not below.
  static constexpr int kMaxTaylorDof = 10;  // 2^N corners
  // The corner bound is tried when its remainder (on the side that wins the interval bound) can
  // raise it by at most this fraction of the interval bound: ‖S(ρ)‖₂ ≤ Σ_j ρ_j (j + 1). (A box may
  // stay wide in a joint that moves little, a light distal link: the test weighs the widths.)
  static constexpr double kTaylorReach = 0.1;

  double remainderWeight(const ConstVecRef& lower, const ConstVecRef& upper, const VecN& curvature) const {
    double h = 0.0, weight = 0.0;
    for (int j = 0; j < n_; ++j) {
      h += 0.5 * (upper[j] - lower[j]);
      weight += 0.5 * std::max(0.0, curvature[j]) * h * h * (j + 1);
    }
    return weight;
  }

  double taylorBound(const ConstVecRef& lower, const ConstVecRef& upper, const VecN& s_lower,
                     const VecN& s_upper, double give_up) const {
    const Eigen::VectorXd& gA = arm_.gravitySineMoments();
    const Eigen::VectorXd& gC = arm_.gravityCosineMoments();
    const VecN center = 0.5 * (lower + upper);
    VecN value(n_), slope(n_), remainder_plus(n_), remainder_minus(n_), below(n_), above(n_);
    double phi = 0.0, h = 0.0, magnitude = 0.0;
    for (int j = 0; j < n_; ++j) {
      below[j] = lower[j] - center[j];
      above[j] = upper[j] - center[j];
      phi += center[j];
      h += std::max(-below[j], above[j]);
      magnitude += std::abs(center[j]);
      value[j] = gA[j] * std::sin(phi) + gC[j] * std::cos(phi);
      slope[j] = gA[j] * std::cos(phi) - gC[j] * std::sin(phi);
      // Rounding: sin, cos within 1 ulp, φ_c and Δφ sums within 4(j+1)·DBL_EPSILON of their
      // magnitudes (as in PlanarArm::gravityTermBounds), s_lin's own two roundings; all of it is
      // below this margin, which is ~1e-13 relative.
      const double margin = 16.0 * (j + 2) * DBL_EPSILON *
                            (amplitude_[j] + std::abs(gA[j]) + std::abs(gC[j])) * (1.0 + h) * (1.0 + magnitude + h);
      remainder_plus[j] = 0.5 * std::max(0.0, -s_lower[j]) * h * h + margin;
      remainder_minus[j] = 0.5 * std::max(0.0, s_upper[j]) * h * h + margin;
          }
    // Corners in turn; t is a proven bound for the corners seen (largest estimate + nudges).
    double t = -std::numeric_limits<double>::infinity(), proven = t;
    VecN s_plus(n_), s_minus(n_);
    const auto admit = [&](const VecN& s) {
      if (structureBelow(s, t)) {
        proven = std::max(proven, t + structureTestMargin(s, t));
      } else {
        const double b = certifiedStructureBound(s);
        proven = std::max(proven, b);
        t = std::max(t, b);
      }
    };
    for (unsigned corner = 0; corner < (1u << n_); ++corner) {
      double delta_phi = 0.0;
      for (int j = 0; j < n_; ++j) {
        delta_phi += (corner >> j) & 1u ? above[j] : below[j];
        const double linear = value[j] + slope[j] * delta_phi;
        s_plus[j] = linear + remainder_plus[j];
        s_minus[j] = remainder_minus[j] - linear;
      }
      admit(s_plus);
      admit(s_minus);
      if (proven >= give_up) return give_up;  // the interval bound is better already
    }
    return proven;
  }

  const PlanarArm& arm_;
  int n_;
  Eigen::VectorXd crest_, amplitude_, weight_;
};

}  // namespace

std::unique_ptr<BoxBound> makePlanarBoxBound(const PlanarArm& arm) {
  return std::make_unique<PlanarBoxBound>(arm);
}

}  // namespace ejtune
