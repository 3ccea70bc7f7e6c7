// The elastic-joint robot (SPEC §1): the plant, which turns a motor torque u into the state's
// rate of change and never decides anything (the controller does that).
//
// State x = [q, θ, q̇, θ̇] (4N). Reduced model:
//   M(q) q̈ + c(q, q̇) + g(q) + K(q − θ) = −F_q q̇ − D(q̇ − θ̇)
//   B θ̈ + K(θ − q)                      = u − F_θ θ̇ − D(θ̇ − q̇)
// Complete model (planar arms, rotor i on link i−1 with reduction n_i, I_ri = B_ii/n_i²):
//   [M + Σ_i I_ri 1_{<i}1_{<i}ᵀ   S] [q̈]              S_ji = B_ii/n_i for j < i, constant,
//   [Sᵀ                           B] [θ̈] = same right-hand sides,  c1 = c2 = 0.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "model/arm.hpp"

namespace ejtune {

enum class DriveModel { reduced, complete };

/// "reduced" / "complete".
inline std::string toString(DriveModel model) { return model == DriveModel::complete ? "complete" : "reduced"; }
/// The one parser of a drive model's name (command line, Python); nothing for any other text.
inline std::optional<DriveModel> driveModelNamed(const std::string& name) {
  if (name == "reduced") return DriveModel::reduced;
  if (name == "complete") return DriveModel::complete;
  return std::nullopt;
}

class ElasticJointPlant {
 public:
  /// Throws InputError for the complete model on a non-planar arm.
  ElasticJointPlant(const Arm& arm, DriveModel model);

  int dof() const { return n_; }
  int stateSize() const { return 4 * n_; }
  DriveModel driveModel() const { return model_; }
  const RigidBodyModel& rigid() const { return *rigid_; }
  const JointDrives& drives() const { return drives_; }
  const Eigen::VectorXd& stiffness() const { return drives_.stiffness; }

  /// ẋ = f(x, u). Allocation-free; x, u, dxdt are raw arrays of 4N, N, 4N doubles.
  void derivatives(const double* x, const double* u, double* dxdt) const;

  /// Total energy: kinetic (links and rotors, with the coupling S in the complete model) plus
  /// gravity potential plus spring energy ½ (q − θ)ᵀ K (q − θ). Conserved when u = 0 and every
  /// dissipation coefficient is zero.
  double energy(const double* x) const;

  /// Motor position that holds the links at rest at q: θ = q + K⁻¹ g(q).
  Eigen::VectorXd restingMotorPosition(const Eigen::VectorXd& q) const;

  /// State at rest at q with θ = q + K⁻¹ g(q) (the spec's default initial state).
  Eigen::VectorXd restingState(const Eigen::VectorXd& q) const;

 private:
  // The 2N×2N inertia [[M + Σ I_ri 1_{<i}1_{<i}ᵀ, S], [Sᵀ, B]] from the link inertia M(q).
  void fullInertia(const MatN& M, Mat2N& A) const;

  int n_;
  DriveModel model_;
  std::shared_ptr<const RigidBodyModel> rigid_;
  JointDrives drives_;
  MatN rotor_link_inertia_;  // Σ_i I_ri 1_{<i}1_{<i}ᵀ (complete model), else zero
  MatN coupling_;            // S (complete model), else zero
};

}  // namespace ejtune
