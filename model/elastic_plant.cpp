#include "model/elastic_plant.hpp"

#include "model/input_error.hpp"
#include "model/spd_solve.hpp"

namespace ejtune {

ElasticJointPlant::ElasticJointPlant(const Arm& arm, DriveModel model)
    : n_(arm.dof()), model_(model), rigid_(arm.rigid), drives_(arm.drives) {
  rotor_link_inertia_ = MatN::Zero(n_, n_);
  coupling_ = MatN::Zero(n_, n_);
  if (model_ == DriveModel::complete) {
    if (arm.planar() == nullptr)
      throw InputError(arm.source_file, 0, "model",
                       "the complete model is defined for planar arms only (SPEC §1)");
    for (int i = 0; i < n_; ++i) {
      const double n_i = drives_.reduction[i];
      const double rotor_spin_inertia = drives_.rotor_inertia[i] / (n_i * n_i);  // I_ri
      for (int j = 0; j < i; ++j) {
        coupling_(j, i) = drives_.rotor_inertia[i] / n_i;  // S_ji = n_i I_ri
        for (int k = 0; k < i; ++k) rotor_link_inertia_(j, k) += rotor_spin_inertia;
      }
    }
  }
}

void ElasticJointPlant::fullInertia(const MatN& M, Mat2N& A) const {
  A.setZero(2 * n_, 2 * n_);
  A.topLeftCorner(n_, n_) = M + rotor_link_inertia_;
  A.topRightCorner(n_, n_) = coupling_;
  A.bottomLeftCorner(n_, n_) = coupling_.transpose();
  A.bottomRightCorner(n_, n_).diagonal() = drives_.rotor_inertia;
}

void ElasticJointPlant::derivatives(const double* x, const double* u, double* dxdt) const {
  using Map = Eigen::Map<const Eigen::VectorXd>;
  const Map q(x, n_), theta(x + n_, n_), qdot(x + 2 * n_, n_), thetadot(x + 3 * n_, n_);
  const Map torque(u, n_);
  const auto& K = drives_.stiffness;
  const auto& D = drives_.damping;

  MatN M(n_, n_);
  VecN bias(n_);  // c(q, q̇) + g(q)
  rigid_->massMatrixAndBias(q, qdot, M, bias);
  const VecN deflection = q - theta;  // q − θ
  const VecN relative_rate = qdot - thetadot;
  Vec2N rhs(2 * n_);
  rhs.head(n_) = -bias - K.cwiseProduct(deflection) - drives_.link_friction.cwiseProduct(qdot) -
                 D.cwiseProduct(relative_rate);
  rhs.tail(n_) = torque + K.cwiseProduct(deflection) -
                 drives_.motor_friction.cwiseProduct(thetadot) + D.cwiseProduct(relative_rate);

  Eigen::Map<Eigen::VectorXd> out(dxdt, 4 * n_);
  out.head(n_) = qdot;
  out.segment(n_, n_) = thetadot;
  if (model_ == DriveModel::reduced) {
    spdSolve(M, rhs.head(n_), out.segment(2 * n_, n_));
    out.tail(n_) = rhs.tail(n_).cwiseQuotient(drives_.rotor_inertia);
  } else {
    Mat2N A(2 * n_, 2 * n_);
    fullInertia(M, A);
    spdSolve(A, rhs, out.tail(2 * n_));
  }
}

double ElasticJointPlant::energy(const double* x) const {
  using Map = Eigen::Map<const Eigen::VectorXd>;
  const Map q(x, n_), theta(x + n_, n_), rates(x + 2 * n_, 2 * n_);
  MatN M(n_, n_);
  rigid_->massMatrix(q, M);
  Mat2N A(2 * n_, 2 * n_);
  fullInertia(M, A);
  const VecN deflection = q - theta;
  return 0.5 * rates.dot(A * rates) + rigid_->potential(q) +
         0.5 * deflection.dot(drives_.stiffness.cwiseProduct(deflection));
}

Eigen::VectorXd ElasticJointPlant::restingMotorPosition(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g(n_);
  rigid_->gravity(q, g);
  return q + g.cwiseQuotient(drives_.stiffness);
}

Eigen::VectorXd ElasticJointPlant::restingState(const Eigen::VectorXd& q) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4 * n_);
  x.head(n_) = q;
  x.segment(n_, n_) = restingMotorPosition(q);
  return x;
}

}  // namespace ejtune
