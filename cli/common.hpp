// Flag sets shared by the subcommands, and how they turn into arms, gains and options.
// Every value is checked before anything is written; a bad one is an InputError naming the flag.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "analysis/gain_set.hpp"
#include "cli/subcommand.hpp"
#include "analysis/simulator.hpp"
#include "model/arm.hpp"
#include "model/elastic_plant.hpp"

namespace ejtune::cli {

struct OutputFlags {
  bool json = false;    ///< --json: one JSON object on stdout, nothing else there
  std::string out_dir;  ///< --out DIR
};
void addOutputFlags(CLI::App* sub, OutputFlags& flags);

/// Prints the result: JSON on stdout with --json, else the human-readable text.
void emit(const OutputFlags& flags, const nlohmann::json& json, const std::string& text);

/// Creates --out DIR (and parents) once all input has been checked; returns it ("" if none).
std::string prepareOutDir(const OutputFlags& flags);

struct ArmFlags {
  std::string path;       ///< ARM, positional
  std::string stiffness;  ///< --stiffness K1,K2,...
};
void addArmFlags(CLI::App* sub, ArmFlags& flags);
Arm loadArm(const ArmFlags& flags);

/// A vector flag: comma-separated `pi` expressions, n entries or one broadcast to all.
Eigen::VectorXd parseVectorFlag(const std::string& text, int n, const std::string& flag);
/// A scalar flag with `pi` expressions.
double parseScalarFlag(const std::string& text, const std::string& flag);

/// Gains and trigger flags (simulate, check, verify, region).
struct GainFlags {
  std::string kp, kd, beta, gamma, gains_file;
  std::string trigger, period, threshold, min_dwell, ramp;
};
void addGainFlags(CLI::App* sub, GainFlags& flags, bool with_trigger);
/// Gains file first, then flags on top. `require` demands kp, kd and beta from one of them.
GainSet resolveGainSet(const GainFlags& flags, int n, bool require = true);

/// Scenario and integration flags of simulate.
struct RunFlags {
  std::string q0, qd, duration, tol, torque_limit, ki;
  std::string controller = "iterative";
  std::string model = "reduced";
};
void addRunFlags(CLI::App* sub, RunFlags& flags);
DriveModel parseDriveModel(const std::string& text);

}  // namespace ejtune::cli
