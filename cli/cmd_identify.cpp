// ejtune identify: K, encoder offsets and payload from logged rest poses, or the poses to log
// (SPEC §8).
#include <cmath>

#include "analysis/identification.hpp"
#include "analysis/pose_plan.hpp"
#include "cli/common.hpp"
#include "model/arm_file.hpp"
#include "model/arm_rewrite.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"
#include "model/text_format.hpp"
#include "reports/identification_report.hpp"

namespace ejtune::cli {
namespace {

struct IdentifyFlags {
  ArmFlags arm;
  OutputFlags output;
  ProgressFlags progress;
  std::string data, plan, payload = "fit", rest_spread, rest_speed;
  std::string candidates, max_passes, encoder_noise, torque_noise, samples_per_pose;
  std::uint64_t seed = 1;
};

int countFlag(const std::string& text, const std::string& flag, double largest) {
  const double x = parseScalarFlag(text, flag);
  if (!(x >= 1) || x != std::floor(x) || x > largest)
    throw InputError(flag, 0, flag, "must be a whole number from 1 to " + formatNumber(largest, 6) + ", not '" + text + "'");
  return static_cast<int>(x);
}

double nonNegativeFlag(const std::string& text, const std::string& flag, double fallback) {
  if (text.empty()) return fallback;
  const double x = parseScalarFlag(text, flag);
  if (!(x >= 0) || !std::isfinite(x)) throw InputError(flag, 0, flag, "must be a finite non-negative number");
  return x;
}

bool payloadFlag(const std::string& text) {
  if (text == "fit") return true;
  if (text == "none") return false;
  throw InputError("--payload", 0, "--payload", "must be fit or none, not '" + text + "'");
}

// Arm files have no key for the encoder offsets (the controller learns θ_d, so o never enters the
// model): they go into the header, for the robot's own configuration.
std::string offsetsLine(const IdentificationResult& result) {
  std::string line = "Encoder offsets o = θ − q − u/K [rad]:";
  for (size_t j = 0; j < result.offset.size(); ++j)
    line += (j ? ", " : " ") + (result.offset[j].value ? formatNumber(*result.offset[j].value, 6) : std::string("undetermined"));
  return line;
}

// The arm file the identification implies, checked by reading it back as an arm file would be.
std::string identifiedArmText(const Arm& arm, const IdentificationResult& result, IdentifiedArm& identified) {
  identified = identifiedArm(arm, result);
  std::vector<std::string> header = {"Identified by ejtune identify from " + std::to_string(result.poses) +
                                         " rest poses: stiffness K and an uncertainty block from the 95 % intervals.",
                                     "Source arm file: " + arm.source_file, offsetsLine(result)};
  for (const auto& note : identified.notes) header.push_back(note + ".");
  const std::string text = rewriteArmFile(arm, identified.stiffness, identified.uncertainty, header);
  parseArmYaml(text, arm.source_file);  // throws if what we write would not load
  return text;
}

int runIdentify(const IdentifyFlags& f, const Arm& arm) {
  RestRules rules;
  rules.max_spread = nonNegativeFlag(f.rest_spread, "--rest-spread", rules.max_spread);
  rules.max_speed = nonNegativeFlag(f.rest_speed, "--rest-speed", rules.max_speed);
  IdentificationOptions options;
  options.payload = payloadFlag(f.payload);
  const RestLog log = readRestLog(f.data, arm.dof(), rules);
  const IdentificationResult result = identify(arm, log, options);
  IdentifiedArm identified;
  const std::string arm_text = identifiedArmText(arm, result, identified);
  const nlohmann::json json = result.toJson();
  if (const std::string out = prepareOutDir(f.output); !out.empty()) {
    writeFileAtomically(out + "/identification.json", jsonText(json) + "\n");
    writeFileAtomically(out + "/arm.yaml", arm_text);
    writeIdentificationReport(out, result, identified.notes, "ejtune identify " + f.arm.path + " --data " + f.data);
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

int runPlan(const IdentifyFlags& f, const Arm& arm) {
  PosePlanOptions options;
  options.poses = countFlag(f.plan, "--plan", PosePlanOptions::kMostPoses);
  if (!f.candidates.empty()) options.candidates = countFlag(f.candidates, "--candidates", PosePlanOptions::kMostCandidates);
  if (!f.max_passes.empty()) options.max_passes = countFlag(f.max_passes, "--max-passes", 1e6);
  if (!f.samples_per_pose.empty()) options.noise.samples = countFlag(f.samples_per_pose, "--samples-per-pose", 1e9);
  options.noise.encoder = nonNegativeFlag(f.encoder_noise, "--encoder-noise", options.noise.encoder);
  options.noise.torque = nonNegativeFlag(f.torque_noise, "--torque-noise", options.noise.torque);
  options.payload = payloadFlag(f.payload);
  options.seed = f.seed;
  if (const auto problem = options.problem()) throw flagError(*problem);
  const PosePlan plan = planRestPoses(arm, options);
  const nlohmann::json json = plan.toJson();
  if (const std::string out = prepareOutDir(f.output); !out.empty()) {
    writeFileAtomically(out + "/plan.json", jsonText(json) + "\n");
    writeFileAtomically(out + "/poses.yaml", plan.posesYaml());
  }
  emit(f.output, json, plan.fullReport() + (f.output.json ? "" : "\n" + plan.posesYaml()));
  return kSuccess;
}

int run(const IdentifyFlags& f) {
  const Arm arm = loadArm(f.arm);
  if (f.data.empty() == f.plan.empty())
    throw InputError("--data", 0, "--data", "give either --data FILE (identify from a log) or --plan N (poses to log)");
  return f.data.empty() ? runPlan(f, arm) : runIdentify(f, arm);
}

const Registrar registrar({5, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<IdentifyFlags>();
  CLI::App* sub = app.add_subcommand("identify", "stiffness, encoder offsets and payload from logged rest poses "
                                                 "(--data), or which poses to log (--plan N)");
  addArmFlags(sub, flags->arm);
  sub->add_option("--data", flags->data, "CSV log: q1..qN, theta1..thetaN, u1..uN [, pose, time, dq.., dtheta..]");
  sub->add_option("--plan", flags->plan, "propose N rest poses (D-optimal) instead");
  sub->add_option("--payload", flags->payload, "fit|none: fit a point payload on the last link (default fit)");
  sub->add_option("--rest-spread", flags->rest_spread, "largest spread of q, θ within a pose [rad] (default 1e-3)");
  sub->add_option("--rest-speed", flags->rest_speed, "largest |dq|, |dθ| in a sample [rad/s] (default 1e-2)");
  sub->add_option("--candidates", flags->candidates, "plan: random candidate poses (default 2000)");
  sub->add_option("--max-passes", flags->max_passes, "plan: exchange passes (default 50)");
  sub->add_option("--seed", flags->seed, "plan: seed of the candidates (default 1)")->check(seedCheck());
  sub->add_option("--encoder-noise", flags->encoder_noise, "plan: encoder noise σ [rad] (default 1e-5)");
  sub->add_option("--torque-noise", flags->torque_noise, "plan: torque noise σ [Nm] (default 0.05)");
  sub->add_option("--samples-per-pose", flags->samples_per_pose, "plan: samples averaged per pose (default 1)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
