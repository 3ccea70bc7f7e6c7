#include "cli/common.hpp"

#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <mutex>

#include <unistd.h>

#include "model/arm_file.hpp"
#include "model/expression.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "cli/interrupt_exit.hpp"
#include "reports/interrupt.hpp"

namespace ejtune::cli {

void addOutputFlags(CLI::App* sub, OutputFlags& flags) {
  sub->add_flag("--json", flags.json, "print one JSON object on stdout (progress goes to stderr)");
  sub->add_option("--out", flags.out_dir, "directory for files (CSV, figures, summary.json)");
}

void emit(const OutputFlags& flags, const nlohmann::json& json, const std::string& text) {
  if (flags.json)
    std::cout << jsonText(json) << std::endl;
  else
    std::cout << text << std::endl;
}

// The error object of an interrupted run (issue 15): {"error": {message, no file/line/field}, "exit": 130}.
namespace {
nlohmann::json interruptedJson(const std::string& message) {
  return {{"error", {{"message", message}, {"file", nullptr}, {"line", nullptr}, {"field", nullptr}}}, {"exit", 130}};
}
}  // namespace

void endRunOnInterrupt(const std::string& subcommand, const OutputFlags& flags, const std::string& what) {
  // The handler may only write fixed text: both strings are made now and live as long as the process.
  static std::string message, json;
  message = "\n" + subcommand + ": interrupted (Ctrl-C) " + what + "\n";
  json = flags.json ? jsonText(interruptedJson(subcommand + ": interrupted (Ctrl-C) " + what)) + "\n" : "";
  installInterruptExit(message.c_str(), json.c_str());
}

void restoreInterrupt() { std::signal(SIGINT, SIG_DFL); }

int reportInterrupted(const OutputFlags& flags, const std::string& message) {
  std::cerr << message << "\n";
  if (flags.json) std::cout << jsonText(interruptedJson(message)) << std::endl;
  return 130;
}

std::string checkOutDir(const OutputFlags& flags) {
  if (flags.out_dir.empty()) return "";
  namespace fs = std::filesystem;
  const auto refuse = [&](const std::string& why) {
    throw InputError(flags.out_dir, 0, "--out", "cannot create the directory: " + why);
  };
  std::error_code ec;
  fs::path at = fs::absolute(flags.out_dir, ec).lexically_normal();
  if (ec) refuse(ec.message());
  // The nearest part of the path that exists (DIR itself, or a parent) must be a directory we may write into.
  while (!fs::exists(at, ec)) {
    if (!at.has_relative_path() || at.parent_path() == at) break;
    at = at.parent_path();
  }
  if (!fs::is_directory(at, ec)) refuse(at.string() + " exists and is not a directory");
  if (::access(at.c_str(), W_OK | X_OK) != 0) refuse(at.string() + " is not writable");
  return flags.out_dir;
}

void makeOutDir(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir, 0, "--out", "cannot create the directory: " + ec.message());
}

std::string prepareOutDir(const OutputFlags& flags) {
  const std::string dir = checkOutDir(flags);
  makeOutDir(dir);
  return dir;
}

void addProgressFlags(CLI::App* sub, ProgressFlags& flags) {
  sub->add_flag("--progress", flags.progress, "progress lines on stderr");
  sub->add_flag("--quiet", flags.quiet, "no progress on stderr (wins over --progress)");
}

bool ProgressFlags::show(bool by_default) const { return !quiet && (progress || by_default); }

ProgressLine stderrLines() {
  return [](const std::string& line) {
    static std::mutex serial;
    std::lock_guard lock(serial);
    std::cerr << line << '\n';
  };
}

void addArmFlags(CLI::App* sub, ArmFlags& flags) {
  sub->add_option("ARM", flags.path, "arm file (YAML, SPEC §9)")->required();
  sub->add_option("--stiffness", flags.stiffness, "joint stiffness K1,K2,... [Nm/rad], overrides the arm file");
}

Arm loadArm(const ArmFlags& flags) {
  Arm arm = loadArmFile(flags.path);
  if (!flags.stiffness.empty()) {
    const Eigen::VectorXd K = parseVectorFlag(flags.stiffness, arm.dof(), "--stiffness");
    for (int i = 0; i < K.size(); ++i)
      if (!(K[i] > 0.0)) throw InputError("--stiffness", 0, "--stiffness", "every stiffness must be positive");
      else if (K[i] > kLargestStiffness)
        throw InputError("--stiffness", 0, "--stiffness", kTooStiff);
    arm = arm.withStiffness(K);
  }
  return arm;
}

void addUncertaintyFlags(CLI::App* sub, UncertaintyFlags& flags) {
  sub->add_option("--payload", flags.payload,
                  "payload mass range LO:HI [kg] (or one mass), a point on the last link; overrides the arm file");
  sub->add_option("--payload-at", flags.payload_at,
                  "where the payload sits: planar X,Y along/across the last link (default its tip), "
                  "URDF X,Y,Z in the last link's frame (default its origin) [m]");
  sub->add_option("--stiffness-tolerance", flags.stiffness_tolerance,
                  "each K_i anywhere in [(1 − r)K_i, (1 + r)K_i], 0 ≤ r < 1");
  sub->add_option("--mass-tolerance", flags.mass_tolerance,
                  "each link mass and inertia scaled by a factor in [1 − r, 1 + r], 0 ≤ r < 1");
}

void applyUncertaintyFlags(const UncertaintyFlags& flags, Arm& arm) {
  Uncertainty& u = arm.uncertainty;
  if (!flags.payload.empty()) {
    const size_t colon = flags.payload.find(':');
    PayloadUncertainty p = u.payload.value_or(PayloadUncertainty{});
    if (colon == std::string::npos) {
      p.mass_lower = p.mass_upper = parseScalarFlag(flags.payload, "--payload");
    } else {
      if (flags.payload.find(':', colon + 1) != std::string::npos)
        throw InputError("--payload", 0, "--payload", "must be LO:HI (one colon) or one mass, not '" + flags.payload + "'");
      p.mass_lower = parseScalarFlag(flags.payload.substr(0, colon), "--payload");
      p.mass_upper = parseScalarFlag(flags.payload.substr(colon + 1), "--payload");
    }
    if (const std::string problem = payloadMassProblem(p.mass_lower, p.mass_upper); !problem.empty())
      throw InputError("--payload", 0, "--payload", problem);
    u.payload = p;
  }
  if (!flags.payload_at.empty()) {
    if (!u.payload)
      throw InputError("--payload-at", 0, "--payload-at", "needs a payload (--payload LO:HI or the arm file's uncertainty.payload)");
    std::vector<double> values;
    try {
      values = evaluateList(flags.payload_at);
    } catch (const std::invalid_argument& e) {
      throw InputError("--payload-at", 0, "--payload-at", e.what());
    }
    const size_t want = arm.kind == ArmKind::planar ? 2 : 3;
    if (values.size() != want)
      throw InputError("--payload-at", 0, "--payload-at",
                       arm.kind == ArmKind::planar ? "needs X,Y (along, across the last link) for a planar arm"
                                                   : "needs X,Y,Z (in the last link's frame) for a URDF arm");
    for (double x : values)
      if (!std::isfinite(x)) throw InputError("--payload-at", 0, "--payload-at", "must be finite");
    u.payload->at = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<int>(want));
  }
  const auto tolerance = [](const std::string& text, const std::string& flag) {
    const double r = parseScalarFlag(text, flag);
    if (const std::string problem = toleranceProblem(r); !problem.empty()) throw InputError(flag, 0, flag, problem);
    return r;
  };
  if (!flags.stiffness_tolerance.empty())
    u.stiffness_tolerance = tolerance(flags.stiffness_tolerance, "--stiffness-tolerance");
  if (!flags.mass_tolerance.empty()) u.mass_tolerance = tolerance(flags.mass_tolerance, "--mass-tolerance");
}

Eigen::VectorXd parseVectorFlag(const std::string& text, int n, const std::string& flag) {
  std::vector<double> values;
  try {
    values = evaluateList(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(flag, 0, flag, e.what());
  }
  if (values.size() == 1) return Eigen::VectorXd::Constant(n, values[0]);
  if (static_cast<int>(values.size()) != n)
    throw InputError(flag, 0, flag,
                     "needs " + std::to_string(n) + " comma-separated values (one per joint) or one, got " +
                         std::to_string(values.size()));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

double parseScalarFlag(const std::string& text, const std::string& flag) {
  try {
    return evaluateExpression(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(flag, 0, flag, e.what());
  }
}

double positiveScalarFlag(const std::string& text, const std::string& flag, double fallback) {
  const double value = text.empty() ? fallback : parseScalarFlag(text, flag);
  if (!(value > 0)) throw InputError(flag, 0, flag, "must be positive");
  return value;
}

Eigen::VectorXd parseLimitFlag(const std::string& text, int n, const std::string& flag) {
  const Eigen::VectorXd limit = parseVectorFlag(text, n, flag);
  for (int i = 0; i < n; ++i)
    if (!(limit[i] > 0) || std::isnan(limit[i])) throw InputError(flag, 0, flag, "every entry must be positive");
  return limit;
}

void addLimitFlags(CLI::App* sub, LimitFlags& flags, const std::string& torque_help) {
  sub->add_option("--torque-limit", flags.torque, torque_help + ", L1,..,LN [Nm] (default: the arm's)");
  sub->add_option("--speed-limit", flags.speed, "largest link speed |q̇_j|, V1,..,VN [rad/s] (default: the arm's)");
  sub->add_option("--spring-torque-limit", flags.spring_torque,
                  "largest spring torque |K_j δ_j| the gears take, S1,..,SN [Nm] (default: the arm's)");
  sub->add_flag("--no-limits", flags.none, "ignore every actuator limit (the arm's and the flags')");
}

ActuatorLimits resolveLimits(const LimitFlags& flags, const Arm& arm) {
  const int n = arm.dof();
  ActuatorLimits limits = arm.actuator_limits;
  if (!flags.torque.empty()) limits.torque = parseLimitFlag(flags.torque, n, "--torque-limit");
  if (!flags.speed.empty()) limits.speed = parseLimitFlag(flags.speed, n, "--speed-limit");
  if (!flags.spring_torque.empty()) limits.spring_torque = parseLimitFlag(flags.spring_torque, n, "--spring-torque-limit");
  return flags.none ? ActuatorLimits{} : limits;
}

void applyLimits(const ActuatorLimits& limits, SimulationOptions& options) {
  options.torque_limit = limits.torque;
  options.speed_limit = limits.speed;
  options.spring_torque_limit = limits.spring_torque;
}

double parseAlphaFlag(const std::string& text) {
  const double alpha = parseScalarFlag(text, "--alpha");
  if (!(alpha > 0) || !std::isfinite(alpha)) throw InputError("--alpha", 0, "--alpha", "must be positive and finite");
  return alpha;
}

UpdateTrigger::Kind parseTriggerKind(const std::string& text) {
  if (const auto kind = triggerKindNamed(text)) return *kind;
  throw InputError("--trigger", 0, "--trigger", std::string("must be ") + kTriggerNames + ", not '" + text + "'");
}

void addGainFlags(CLI::App* sub, GainFlags& flags, bool with_trigger) {
  sub->add_option("--kp", flags.kp, "K_P, diagonal: K1,K2,... or one value for all");
  sub->add_option("--kd", flags.kd, "K_D, diagonal");
  sub->add_option("--beta", flags.beta, "β > 0 (the PD acts with K_P/β)");
  sub->add_option("--gamma", flags.gamma, "γ, the design number of conditions (a) and (d)");
  sub->add_option("--gains", flags.gains_file, "gains file (YAML, as `tune --out` writes); flags override it");
  if (!with_trigger) return;
  sub->add_option("--trigger", flags.trigger, "when an iteration ends: timer|velocity|either (default timer)");
  sub->add_option("--period", flags.period, "timer period T [s] (default 3)");
  sub->add_option("--threshold", flags.threshold, "velocity threshold on ‖θ̇‖ [rad/s] (default 1e-3)");
  sub->add_option("--min-dwell", flags.min_dwell, "shortest iteration for velocity/either [s] (default 0.5)");
  sub->add_option("--ramp", flags.ramp, "reference ramp time S [s] (default 0: a step)");
  sub->add_option("--ramp-speed", flags.ramp_speed,
                  "stretch each ramp so its peak motor speed stays within V1,..,VN [rad/s] (default: none)");
}

GainSet resolveGainSet(const GainFlags& flags, int n, bool require) {
  GainSet set;
  bool have_kp = false, have_kd = false, have_beta = false;
  if (!flags.gains_file.empty()) {
    set = readGainSet(flags.gains_file, n);
    have_kp = have_kd = have_beta = true;
  }
  if (!flags.kp.empty()) set.gains.kp = parseVectorFlag(flags.kp, n, "--kp"), have_kp = true;
  if (!flags.kd.empty()) set.gains.kd = parseVectorFlag(flags.kd, n, "--kd"), have_kd = true;
  if (!flags.beta.empty()) set.gains.beta = parseScalarFlag(flags.beta, "--beta"), have_beta = true;
  if (require) {
    if (!have_kp) throw InputError("--kp", 0, "--kp", "is required (or --gains FILE)");
    if (!have_kd) throw InputError("--kd", 0, "--kd", "is required (or --gains FILE)");
    if (!have_beta) throw InputError("--beta", 0, "--beta", "is required (or --gains FILE)");
  }
  if (!flags.gamma.empty()) set.gamma = parseScalarFlag(flags.gamma, "--gamma");
  if (!flags.trigger.empty()) set.trigger.kind = parseTriggerKind(flags.trigger);
  if (!flags.period.empty()) set.trigger.period = parseScalarFlag(flags.period, "--period");
  if (!flags.threshold.empty()) set.trigger.threshold = parseScalarFlag(flags.threshold, "--threshold");
  if (!flags.min_dwell.empty()) set.trigger.min_dwell = parseScalarFlag(flags.min_dwell, "--min-dwell");
  if (!flags.ramp.empty()) set.ramp = parseScalarFlag(flags.ramp, "--ramp");
  if (!flags.ramp_speed.empty()) set.ramp_speed = parseLimitFlag(flags.ramp_speed, n, "--ramp-speed");
  if (const auto problem = set.problem()) throw flagError(*problem);  // the library's rules (GainSet::problem)
  if (set.ramp > set.trigger.period && set.trigger.kind != UpdateTrigger::Kind::velocity)
    std::cerr << "ejtune: warning: the ramp (" << set.ramp << " s) is longer than the period ("
              << set.trigger.period << " s): an update then cuts the ramp short and u jumps there\n";
  return set;
}

void addRunFlags(CLI::App* sub, RunFlags& flags) {
  sub->add_option("--q0", flags.q0, "initial link position, at rest with θ0 = q0 + K⁻¹g(q0) [rad]")->required();
  sub->add_option("--qd", flags.qd, "desired link position q_d [rad]")->required();
  sub->add_option("--duration", flags.duration, "horizon [s] (default 12)");
  sub->add_option("--tol", flags.tol, "convergence tolerance on ‖q − q_d‖∞ [rad] (default 1e-3)");
  addLimitFlags(sub, flags.limits, "largest |u_j| the motors give (they saturate there)");
  sub->add_option("--controller", flags.controller, "iterative|pd|pd-gravity|pid (default iterative)");
  sub->add_option("--model", flags.model, "reduced|complete (default reduced)");
  sub->add_option("--ki", flags.ki, "PID integral gain K_I (default 0.5·K_P/β) [Nm/(rad s)]");
}

DriveModel parseDriveModel(const std::string& text) {
  if (const auto model = driveModelNamed(text)) return *model;
  throw InputError("--model", 0, "--model", "must be reduced or complete, not '" + text + "'");
}

CLI::Validator seedCheck() {
  return CLI::Validator(
      [](std::string& text) {
        const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
        return digits ? std::string() : "must be a non-negative integer, not '" + text + "'";
      },
      "SEED");
}

void addScenarioFlags(CLI::App* sub, ScenarioFlags& flags, const std::string& seed_help, const std::string& q0_help,
                      const std::string& qd_help) {
  sub->add_option("--scenarios", flags.file, "scenario file: a YAML list of {q0, qd}");
  sub->add_option("--random", flags.random, "N random start/target pairs over the joint domain (or the --workspace box)");
  sub->add_option("--workspace", flags.workspace,
                  "workspace file: YAML {q0: [[lo, hi], ..], qd: [[lo, hi], ..]} in rad, the box random pairs come from");
  sub->add_option("--seed", flags.seed, seed_help)->check(seedCheck());
  sub->add_option("--q0", flags.q0, q0_help);
  sub->add_option("--qd", flags.qd, qd_help);
}

std::vector<Scenario> resolveScenarioFlags(const ScenarioFlags& flags, const Arm& arm, const WorkspaceBox& box) {
  ScenarioRequest request;
  request.file = flags.file;
  request.random = flags.random;
  request.seed = flags.seed;
  request.box = box;
  const int n = arm.dof();
  if (!flags.q0.empty()) request.q0 = parseVectorFlag(flags.q0, n, "--q0");
  if (!flags.qd.empty()) request.qd = parseVectorFlag(flags.qd, n, "--qd");
  return resolveScenarios(request, arm);
}

WorkspaceBox resolveWorkspace(const ScenarioFlags& flags, const Arm& arm) {
  return flags.workspace.empty() ? jointDomainBox(arm) : readWorkspaceFile(flags.workspace, arm);
}

}  // namespace ejtune::cli
