// Random spatial chains for the spatial_* tests: arbitrary joint placements, axes, masses and
// inertias, so that no special structure (parallel axes, coms on axes) hides an error.
#pragma once

#include <random>
#include <vector>

#include "model/spatial_chain.hpp"

namespace ejtune::testing {

inline std::vector<SpatialJointDescription> randomJoints(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto vec = [&] { return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)); };
  std::vector<SpatialJointDescription> joints(n);
  for (int i = 0; i < n; ++i) {
    auto& j = joints[i];
    j.name = "j" + std::to_string(i + 1);
    j.origin_rotation =
        Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized().toRotationMatrix();
    j.origin_translation = 0.3 * vec();
    j.axis = vec().normalized();
    j.mass = 1.0 + 2.0 * (unit(rng) + 1.0);
    j.com = 0.2 * vec();
    Eigen::Matrix3d A;
    A << vec(), vec(), vec();
    A *= 0.2;
    j.inertia = A * A.transpose() + 0.01 * Eigen::Matrix3d::Identity();
  }
  return joints;
}

inline SpatialChain randomChain(int n, unsigned seed, bool rotor_masses = true) {
  std::mt19937 rng(seed);
  auto joints = randomJoints(n, rng);
  std::vector<double> rotor;
  if (rotor_masses)
    for (int i = 0; i < n; ++i) rotor.push_back(0.5 * i);
  return SpatialChain::fromJointDescriptions(joints, 9.81, rotor);
}

inline Eigen::VectorXd randomConfiguration(int n, std::mt19937& rng, double scale = 3.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd q(n);
  for (int i = 0; i < n; ++i) q[i] = u(rng);
  return q;
}

}  // namespace ejtune::testing
