// Degenerate geometry, found at load (issue 25): a link 1e-300 m long, or a URDF link with no
// inertia about its own axis, leaves M(q) singular to working precision, and the simulator's
// M(q)⁻¹ then turns the first step into infinities. Each joint j is checked by its articulated
// pivot: the inertia joint j feels with the joints beyond it free, the j-th pivot of M = U D Uᵀ
// factored from the tip (the Schur complement of the links beyond j). Link j (with everything it
// carries) is degenerate when that pivot is not positive to working precision: at most
// kPivotTolerance times M's largest diagonal entry, where the factorization of M, and so every
// acceleration, has lost all its digits. A light or short link above that is legitimate: it is
// stiff, and the simulator's stiffness estimate deals with it (analysis/stiffness.hpp).
#pragma once

#include <optional>

#include <Eigen/Core>

#include "model/rigid_body_model.hpp"

namespace ejtune {

struct JointLimits;

/// 64 ε: a pivot this small relative to M's scale carries no correct digit after the
/// factorization's rounding (about n ε ‖M‖ for n ≤ 64 joints).
inline constexpr double kPivotTolerance = 64.0 * 2.220446049250313e-16;

struct DegenerateLink {
  int joint = 0;           ///< 0-based: the link moved by this joint (and what it carries)
  double pivot = 0.0;      ///< its articulated pivot [kg m²]
  double scale = 0.0;      ///< M's largest diagonal entry there [kg m²]
  Eigen::VectorXd q;       ///< the pose
};

/// The first joint, from the tip, whose articulated pivot is not positive to working precision
/// (or not finite) at q = 0 and at four fixed poses inside limits (a full turn where none).
std::optional<DegenerateLink> degenerateLink(const RigidBodyModel& model, const JointLimits* limits);

}  // namespace ejtune
