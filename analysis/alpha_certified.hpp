// The certified α bound (SPEC §3): branch and bound over boxes of the domain. Every box carries an
// upper bound of f = ‖∂g/∂q‖₂ that provably holds on it; the largest bound over the boxes not yet
// discarded bounds α. Boxes are split best-first (the one with the largest bound), points inside
// them are evaluated for the lower bound (and polished locally when they improve it), and a box
// whose bound does not exceed the lower bound is discarded. Stops when
// upper − lower ≤ relative_gap · lower ("gap reached"), or at the box or time budget ("budget").
#pragma once

#include <atomic>

#include <memory>
#include <string>

#include "analysis/alpha.hpp"
#include "analysis/alpha_objective.hpp"
#include "analysis/alpha_sampling.hpp"

namespace ejtune {

/// A proven bound of f over a box, and a point in the box worth evaluating.
class BoxBound {
 public:
  virtual ~BoxBound() = default;
  /// Returns u with f(q) ≤ u for every lower ≤ q ≤ upper (rounding included). Sets `candidate`
  /// to a point of the box where f is likely large.
  virtual double bound(const ConstVecRef& lower, const ConstVecRef& upper, VecRef candidate) const = 0;
  /// The coordinate to bisect: the widest, weighted by how strongly it moves H.
  virtual int splitDimension(const ConstVecRef& lower, const ConstVecRef& upper) const;
  virtual const char* name() const = 0;
};

/// The generic bound from RigidBodyModel::gravityJacobianEnclosure, or nullptr when the model
/// has no enclosure.
std::unique_ptr<BoxBound> makeEnclosureBoxBound(const RigidBodyModel& model, const AlphaDomain& domain);

/// The bound AlphaOptions::box_bound asks for: the planar structure for planar arms (unless the
/// enclosure is forced), else the model's enclosure (nullptr when it has none). Throws InputError
/// when the planar bound is forced on another kind.
std::unique_ptr<BoxBound> chooseBoxBound(const Arm& arm, const AlphaDomain& domain, AlphaOptions::BoxBound choice);

struct CertifiedOutcome {
  AlphaPoint best;           ///< the best evaluated point (a lower bound)
  double upper = 0.0;        ///< proven bound on α over the domain
  std::string stop_reason;   ///< "gap reached" or "budget (boxes)" / "budget (time)"
  long boxes = 0;            ///< boxes bounded
  long evaluations = 0;      ///< f evaluations (candidates and polishes)
  long peak_open_boxes = 0;  ///< largest number of boxes waiting at once
  int polishes = 0;
  double root_bound = 0.0;   ///< the bound over the whole domain, before any split
  double seconds = 0.0;
};

struct CertifiedBudget {
  double relative_gap = 1e-9;
  long max_boxes = 2'000'000;
  double max_seconds = 60.0;
  ProgressLine progress;  ///< set: a line a second from 1 s on
  const std::atomic<bool>* cancel = nullptr;  ///< set: stop at the next check ("interrupted")
};

/// Branch and bound from `start` (a known lower bound, may be empty: value 0).
CertifiedOutcome certifyAlpha(const AlphaObjective& objective, const AlphaDomain& domain,
                              const BoxBound& box_bound, const AlphaPoint& start,
                              const CertifiedBudget& budget);

/// Upper bound of λ_max of a symmetric matrix, safe against rounding: Eigen's symmetric solver
/// (Householder tridiagonalization, implicit QR) is backward stable, its eigenvalues are exact
/// for S + E with ‖E‖₂ ≤ p(n)·u·‖S‖₂, p(n) a modest polynomial (Golub & Van Loan §8.3); with
/// Weyl's inequality λ_max(S) ≤ λ̂_max + ‖E‖₂. `scale` must bound ‖S‖₂ (and the errors made in
/// forming S); the margin 1e-12·scale exceeds p(n)·u·scale ≈ 1e-14·scale for n ≤ 16 by far.
double safeLargestEigenvalue(const MatN& S, double scale);

}  // namespace ejtune
