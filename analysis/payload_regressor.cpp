// Payload regressor from 1-kg probes (analysis/payload_regressor.hpp).
#include "analysis/payload_regressor.hpp"

#include "model/uncertain_plant.hpp"

namespace ejtune {
namespace {

// The nominal arm carrying 1 kg at `at` (empty: no payload).
std::shared_ptr<const RigidBodyModel> probe(const Arm& arm, const Eigen::VectorXd& at) {
  Arm carrier = arm;
  PlantParameters parameters = PlantParameters::nominal(arm.dof());
  carrier.uncertainty = Uncertainty{};
  if (at.size() > 0) {
    carrier.uncertainty.payload = PayloadUncertainty{1.0, 1.0, at};
    parameters.payload_mass = 1.0;
  }
  return plantFor(carrier, parameters).rigid;
}

Eigen::VectorXd gravityOf(const RigidBodyModel& model, const Eigen::VectorXd& q) {
  Eigen::VectorXd g(model.dof());
  model.gravity(q, g);
  return g;
}

}  // namespace

PayloadRegressor::PayloadRegressor(const Arm& arm) : dof_(arm.dof()) {
  const int dim = arm.kind == ArmKind::planar ? 2 : 3;
  nominal_ = probe(arm, Eigen::VectorXd());
  at_origin_ = probe(arm, Eigen::VectorXd::Zero(dim));
  for (int k = 0; k < dim; ++k) probes_.push_back(probe(arm, Eigen::VectorXd::Unit(dim, k)));
}

Eigen::VectorXd PayloadRegressor::nominal(const Eigen::VectorXd& q) const { return gravityOf(*nominal_, q); }

Eigen::MatrixXd PayloadRegressor::columns(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd Y(dof_, parameters());
  const Eigen::VectorXd origin = gravityOf(*at_origin_, q);
  Y.col(0) = origin - nominal(q);
  for (size_t k = 0; k < probes_.size(); ++k) Y.col(k + 1) = gravityOf(*probes_[k], q) - origin;
  return Y;
}

}  // namespace ejtune
