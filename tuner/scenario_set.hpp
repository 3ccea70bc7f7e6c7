// The start/target pairs a gain set is tuned and verified on (SPEC §5): a YAML file (a list of
// {q0, qd}), random draws over the joint domain reproducible with a seed, or the seed report's
// scenario (SPEC §7). Every start is at rest with θ0 = q0 + K⁻¹g(q0) (SPEC §2).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/arm.hpp"
#include "tuner/scenario.hpp"
#include "tuner/workspace.hpp"

namespace ejtune {


/// Reads a scenario file: a YAML list of maps {q0: [...], qd: [...]}, entries numbers or `pi`
/// expressions ("pi/4"), n per vector. Throws InputError naming the file, line and field.
std::vector<Scenario> readScenarioFile(const std::string& path, int n);

/// Writes scenarios in the format readScenarioFile reads.
void writeScenarioFile(const std::string& path, const std::vector<Scenario>& scenarios);

/// `count` pairs drawn uniformly over the joint domain: the arm's limit box when it has one,
/// else [−π, π) per joint (the torus). Reproducible for a given seed.
std::vector<Scenario> randomScenarios(const Arm& arm, int count, std::uint64_t seed);

/// SPEC §7: q0 = (−π/2, 0, 0), q_d = (π/4, 0, π/2); defined for 3-joint arms only.
Scenario seedScenario();

/// How the command line asks for a scenario set.
struct ScenarioRequest {
  std::string file;                    ///< --scenarios FILE
  std::optional<int> random;           ///< --random N
  std::uint64_t seed = 1;              ///< --seed S
  std::optional<Eigen::VectorXd> q0;   ///< --q0 (with --qd): always part of the set
  std::optional<Eigen::VectorXd> qd;
  /// --workspace FILE: random pairs come from its box instead of the joint domain.
  std::optional<WorkspaceBox> box;
};

/// The set a request names. Without file or --random: the seed scenario for 3-joint arms,
/// else `--random 4 --seed S` (documented default). --q0/--qd, when given, come first.
std::vector<Scenario> resolveScenarios(const ScenarioRequest& request, const Arm& arm);

/// Scenarios the tuner never saw, for verification: `count` random pairs with seed + 1.
std::vector<Scenario> heldOutScenarios(const Arm& arm, int count, std::uint64_t tuning_seed);

/// The held-out workspace sample of tune (SPEC §5): pairs never seen by the tuner.
inline constexpr int kDefaultHeldOutPairs = 100;

/// Number of random scenarios used when a non-3-joint arm gets no scenario flags.
inline constexpr int kDefaultRandomScenarios = 4;
/// The most scenarios a set may hold (--random N or a file): each is a full simulation per
/// verification; more is a budget error (exit 2), not an hours-long run.
inline constexpr int kMaxScenarios = 1000;

}  // namespace ejtune
