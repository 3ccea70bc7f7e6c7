// Arms shared by the model and plant tests: the seed arm (SPEC §1) built in code, an arm with
// off-axis centres of mass, explicit inertias and rotor masses, which exercises every term, and
// the 4R example arm of arms/.
#pragma once

#include <vector>

#include "model/arm.hpp"
#include "model/arm_file.hpp"

namespace ejtune::test_arms {

inline Arm seed() {
  return makePlanarArm("seed", {{1.0, 10.0, 0.5, 0.0, 10.0 / 12}, {1.0, 7.5, 0.5, 0.0, 7.5 / 12},
                                {1.0, 5.0, 0.5, 0.0, 5.0 / 12}},
                       9.81, Eigen::Vector3d(14210, 29800, 13500), Eigen::Vector3d::Ones());
}

/// `reduction` sets n_i (complete model); small values make the rotor coupling S = B/n large.
inline Arm offAxis(const Eigen::Vector3d& reduction = Eigen::Vector3d::Constant(100.0)) {
  Arm arm = makePlanarArm("offaxis", {{0.8, 6.0, 0.35, 0.04, 0.3}, {0.6, 4.0, 0.25, -0.07, 0.2},
                                      {0.5, 2.5, 0.3, 0.06, 0.05}},
                          9.81, Eigen::Vector3d(3000, 2500, 1800), Eigen::Vector3d(0.8, 0.6, 0.4));
  arm.drives.rotor_mass = Eigen::Vector3d(3.0, 2.0, 1.5);
  arm.drives.reduction = reduction;
  rebuildPlanarModel(arm);
  return arm;
}

/// arms/planar-4r-offaxis.yaml, read as a user's file is.
inline Arm example4r() { return loadArmFile(EJTUNE_SOURCE_DIR "/arms/planar-4r-offaxis.yaml"); }

/// The planar arms the model tests run every check on.
inline std::vector<Arm> planarArms() { return {seed(), offAxis(), example4r()}; }

}  // namespace ejtune::test_arms
