// Flag sets shared by the subcommands, and how they turn into arms, gains and options.
// Every value is checked before anything is written; a bad one is an InputError naming the flag.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/gain_set.hpp"
#include "cli/subcommand.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"
#include "model/progress_line.hpp"
#include "tuner/scenario_set.hpp"

namespace ejtune::cli {

struct OutputFlags {
  bool json = false;    ///< --json: one JSON object on stdout, nothing else there
  std::string out_dir;  ///< --out DIR
};
void addOutputFlags(CLI::App* sub, OutputFlags& flags);

/// Prints the result: JSON on stdout with --json, else the human-readable text.
void emit(const OutputFlags& flags, const nlohmann::json& json, const std::string& text);

/// Ctrl-C for a run that writes nothing until it ends (simulate, check, alpha, verify, tune): the
/// process ends at once with status 130 and "<subcommand>: interrupted (Ctrl-C) <what>" on stderr,
/// and under --json the error object on stdout. Call restoreInterrupt() before writing results.
void endRunOnInterrupt(const std::string& subcommand, const OutputFlags& flags, const std::string& what);
void restoreInterrupt();
/// A run that stopped on Ctrl-C at one of its checks: `message` on stderr and, under --json, the
/// error object {"error": {"message": ..}, "exit": 130} on stdout. Returns 130.
int reportInterrupted(const OutputFlags& flags, const std::string& message);

/// --out DIR checked, not created (issue 25: an exit 2 leaves no directory behind): InputError
/// when it is a file, lies under one, or its nearest existing parent is not writable. Returns it
/// ("" if none). The run then makes it with makeOutDir just before it writes its first file, so
/// input found bad while the run goes (an α too small for the stiffness, say) leaves nothing.
std::string checkOutDir(const OutputFlags& flags);
/// Creates `dir` and its parents ("" does nothing); InputError naming --out when it cannot.
void makeOutDir(const std::string& dir);
/// checkOutDir, then makeOutDir: for a run whose result is in hand (nothing left to find bad).
std::string prepareOutDir(const OutputFlags& flags);

/// --progress and --quiet, on every subcommand (each has its own default).
struct ProgressFlags {
  bool progress = false, quiet = false;
  /// Whether to print progress: --quiet wins, then --progress, then the subcommand's default.
  bool show(bool by_default) const;
};
void addProgressFlags(CLI::App* sub, ProgressFlags& flags);
/// The command line's default for every library callback: each line on stderr, as ejtune has
/// always printed it (the calls are serialized, so lines from worker threads never interleave).
ProgressLine stderrLines();

struct ArmFlags {
  std::string path;       ///< ARM, positional
  std::string stiffness;  ///< --stiffness K1,K2,...
};
void addArmFlags(CLI::App* sub, ArmFlags& flags);
Arm loadArm(const ArmFlags& flags);

/// What the user does not know (SPEC §5, §8): --payload LO:HI, --payload-at X,Y[,Z],
/// --stiffness-tolerance r, --mass-tolerance r. They override the arm file's `uncertainty:`.
struct UncertaintyFlags {
  std::string payload, payload_at, stiffness_tolerance, mass_tolerance;
};
void addUncertaintyFlags(CLI::App* sub, UncertaintyFlags& flags);
/// Puts the flags on top of arm.uncertainty. InputError naming the flag for a bad value.
void applyUncertaintyFlags(const UncertaintyFlags& flags, Arm& arm);

/// A vector flag: comma-separated `pi` expressions, n entries or one broadcast to all.
Eigen::VectorXd parseVectorFlag(const std::string& text, int n, const std::string& flag);
/// A scalar flag with `pi` expressions.
double parseScalarFlag(const std::string& text, const std::string& flag);
/// A scalar flag that must be positive (tolerances, horizons, budgets); `fallback` when not given.
double positiveScalarFlag(const std::string& text, const std::string& flag, double fallback);
/// A per-joint limit flag (--torque-limit, --speed-limit, --spring-torque-limit, --ramp-speed):
/// every entry positive.
Eigen::VectorXd parseLimitFlag(const std::string& text, int n, const std::string& flag);

/// Actuator limits (SPEC §2, §9): the arm's (arm file, URDF <limit>), each overridden by its flag;
/// --no-limits drops every one of them.
struct LimitFlags {
  std::string torque, speed, spring_torque;
  bool none = false;
};
/// `torque_help` says what the torque limit does in that subcommand.
void addLimitFlags(CLI::App* sub, LimitFlags& flags, const std::string& torque_help);
ActuatorLimits resolveLimits(const LimitFlags& flags, const Arm& arm);
/// The simulator's options for those limits: the torque saturates, speed and spring torque are measured.
void applyLimits(const ActuatorLimits& limits, SimulationOptions& options);
/// --alpha: the user's α, taken as an upper bound on ‖∂g/∂q‖₂; positive and finite.
double parseAlphaFlag(const std::string& text);
/// --trigger: timer|velocity|either.
UpdateTrigger::Kind parseTriggerKind(const std::string& text);

/// Gains and trigger flags (simulate, check, verify, region).
struct GainFlags {
  std::string kp, kd, beta, gamma, gains_file;
  std::string trigger, period, threshold, min_dwell, ramp, ramp_speed;
};
void addGainFlags(CLI::App* sub, GainFlags& flags, bool with_trigger);
/// Gains file first, then flags on top. `require` demands kp, kd and beta from one of them.
GainSet resolveGainSet(const GainFlags& flags, int n, bool require = true);

/// Scenario and integration flags of simulate.
struct RunFlags {
  std::string q0, qd, duration, tol, ki;
  LimitFlags limits;
  std::string controller = "iterative";
  std::string model = "reduced";
};
void addRunFlags(CLI::App* sub, RunFlags& flags);
DriveModel parseDriveModel(const std::string& text);

/// For a seed flag: CLI11 would read "-1" into an unsigned seed as 2^64 − 1.
CLI::Validator seedCheck();

/// The scenario set of tune and verify: --scenarios FILE, --random N, --seed S, --q0/--qd.
struct ScenarioFlags {
  std::string file, q0, qd;
  std::string workspace;           ///< --workspace FILE: the box random pairs are drawn from
  std::optional<int> random;
  std::uint64_t seed = 1;
};
/// The help of --seed, --q0 and --qd says what the set is for in that subcommand.
void addScenarioFlags(CLI::App* sub, ScenarioFlags& flags, const std::string& seed_help, const std::string& q0_help,
                      const std::string& qd_help);
/// The workspace box of the flags: the --workspace file's, else the joint domain.
WorkspaceBox resolveWorkspace(const ScenarioFlags& flags, const Arm& arm);
/// The set the flags name, random pairs drawn from `box` (resolveWorkspace; resolveScenarios: a
/// bad file or pair is an InputError).
std::vector<Scenario> resolveScenarioFlags(const ScenarioFlags& flags, const Arm& arm, const WorkspaceBox& box);

}  // namespace ejtune::cli
