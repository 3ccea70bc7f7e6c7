// The workspace a gain set is deployed on (SPEC §5 "The workspace"): the box of start/target
// pairs, either the joint domain (the arm's limits, else [−π, π) per joint) or the box of a
// `--workspace FILE` ({q0: [[lo, hi], ..], qd: [[lo, hi], ..]} in rad), and seeded uniform draws
// of pairs from it. Users run one gain set for every move, so tuning and verification are judged
// on such draws, not on the given pairs alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/arm.hpp"
#include "tuner/scenario.hpp"

namespace ejtune {

struct WorkspaceBox {
  Eigen::VectorXd q0_lower, q0_upper;  ///< starts
  Eigen::VectorXd qd_lower, qd_upper;  ///< targets
  std::string source = "joint domain"; ///< "joint domain" or the file's path
};

/// The joint domain as a box: the arm's limits when it has them, else [−π, π) per joint.
WorkspaceBox jointDomainBox(const Arm& arm);

/// Reads a workspace file for an n-joint arm. Every range lies within the joint domain's box
/// (limits of the arm, when it has them). Throws InputError naming the file, line and field.
WorkspaceBox readWorkspaceFile(const std::string& path, const Arm& arm);

/// `count` pairs uniform over the box, reproducible for a seed (the same numbers on every
/// platform); origin "PREFIX:SEED#K". Over the joint domain these are randomScenarios' pairs.
std::vector<Scenario> workspaceSample(const WorkspaceBox& box, int count, std::uint64_t seed,
                                      const std::string& prefix = "random");

}  // namespace ejtune
