// What every α method maximizes (SPEC §3): f(q) = ‖∂g/∂q(q)‖₂ = max_i |λ_i(H(q))|, H = ∂²U/∂q²,
// over the domain (the torus, or the joint-limit box).
#pragma once

#include <string>

#include "model/arm.hpp"

namespace ejtune {

/// The α domain as a box. On the torus it is [−π, π]^N, one period of f in every q_i.
struct AlphaDomain {
  Eigen::VectorXd lower, upper;
  bool torus = true;
  int dof() const { return static_cast<int>(lower.size()); }
  Eigen::VectorXd center() const { return 0.5 * (lower + upper); }
  /// A point of the domain equivalent to q (wrapped into [−π, π) on the torus, clamped otherwise).
  Eigen::VectorXd normalize(const Eigen::VectorXd& q) const;
  const char* name() const { return torus ? "torus" : "limits"; }
};

/// The arm's limits when given, else the torus.
AlphaDomain alphaDomain(const Arm& arm);

/// f and its gradient, counting evaluations. One object per α computation (not shared between
/// threads: the counter is plain).
class AlphaObjective {
 public:
  explicit AlphaObjective(const RigidBodyModel& model);

  int dof() const { return model_.dof(); }
  const RigidBodyModel& model() const { return model_; }

  /// f(q) = ‖H(q)‖₂.
  double value(const ConstVecRef& q) const;

  /// Whether f(q) may exceed t; false means f(q) < t (up to rounding). Planar arms answer with
  /// two O(N) pivot tests (alpha_structure.hpp) instead of computing f: most samples of a search
  /// fall below the values kept, and need no eigenvalue. Counts as an evaluation when it answers
  /// false (when true, the caller evaluates f, which counts).
  bool mayExceed(const ConstVecRef& q, double t) const;

  /// f(q) and ∂f/∂q = sign(λ) vᵀ(∂H/∂q_l)v, λ the eigenvalue of largest modulus and v its unit
  /// eigenvector (valid where that eigenvalue is simple). Planar arms in closed form:
  /// vᵀ(∂H/∂q_l)v = −Σ_{j≥l} s'_j (u_jᵀv)², s'_j = g0(A_j cos φ_j − C_j sin φ_j), u_j the
  /// indicator of the joints 1..j (alpha_planar.hpp); other models by central differences of H.
  double valueAndGradient(const ConstVecRef& q, VecRef gradient) const;

  long evaluations() const { return evaluations_; }

 private:
  const RigidBodyModel& model_;
  const PlanarArm* planar_;
  mutable long evaluations_ = 0;
};

}  // namespace ejtune
