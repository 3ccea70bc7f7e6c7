// ejtune check: the convergence conditions (a)–(d), ρ_bound, the global gain of the infinite-dwell
// map and, with --qd, its static sequence and ρ_local (SPEC §4, §8).
#include <cmath>
#include <fstream>
#include <iostream>

#include "analysis/check.hpp"
#include "cli/common.hpp"
#include "cli/sampling_flags.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"

namespace ejtune::cli {
namespace {

struct CheckFlags {
  ArmFlags arm;
  SamplingFlags sampling;
  UncertaintyFlags uncertainty;
  GainFlags gains;
  OutputFlags output;
  std::string qd, q0, alpha, tol, iterations, reduction, samples, seed;
  bool no_global = false;
  ProgressFlags progress;
};

double positiveFlag(const std::string& text, const std::string& flag) {
  const double v = parseScalarFlag(text, flag);
  if (!(v > 0.0) || !std::isfinite(v)) throw InputError(flag, 0, flag, "must be a positive finite number");
  return v;
}

long countFlag(const std::string& text, const std::string& flag, long minimum) {
  const double v = parseScalarFlag(text, flag);
  if (!(v >= minimum) || v != std::floor(v) || v > 1e9)
    throw InputError(flag, 0, flag, "must be a whole number ≥ " + std::to_string(minimum));
  return static_cast<long>(v);
}

int run(const CheckFlags& f) {
  Arm arm = loadArm(f.arm);
  applySamplingFlags(f.sampling, arm);
  applyUncertaintyFlags(f.uncertainty, arm);
  const int n = arm.dof();
  const GainSet set = resolveGainSet(f.gains, n);
  CheckOptions options;
  if (set.gamma) {
    if (!std::isfinite(*set.gamma)) throw InputError("--gamma", 0, "--gamma", "must be a finite number");
    options.conditions.gamma = *set.gamma;
  }
  if (!f.alpha.empty()) options.alpha = positiveFlag(f.alpha, "--alpha");
  if (!f.qd.empty()) options.q_desired = parseVectorFlag(f.qd, n, "--qd");
  if (!f.q0.empty()) {
    if (f.qd.empty()) throw InputError("--q0", 0, "--q0", "needs --qd (it starts the static sequence)");
    options.q0 = parseVectorFlag(f.q0, n, "--q0");
  }
  if (!f.tol.empty()) options.static_map.tolerance = positiveFlag(f.tol, "--tol");
  if (!f.iterations.empty()) options.static_map.max_iterations = static_cast<int>(countFlag(f.iterations, "--iterations", 1));
  if (!f.reduction.empty()) {
    options.conditions.reduction = positiveFlag(f.reduction, "--reduction");
    if (!(options.conditions.reduction < 1.0))
      throw InputError("--reduction", 0, "--reduction", "must be between 0 and 1");
  }
  if (!f.samples.empty()) {
    options.global.samples = countFlag(f.samples, "--samples", 1);
    options.alpha_options.samples = options.global.samples;
  }
  if (!f.seed.empty()) {
    options.global.seed = static_cast<std::uint64_t>(countFlag(f.seed, "--seed", 0));
    options.alpha_options.seed = options.global.seed;
  }
  options.global_gain = !f.no_global;
  options.alpha_options.progress = f.progress.show(false);
  options.alpha_options.on_progress = stderrLines();
  if (const auto problem = options.problem()) throw flagError(*problem);  // CheckOptions' rules
  const std::string out = checkOutDir(f.output);

  endRunOnInterrupt("check", f.output, "before the checks were done; nothing was written");
  const CheckResult result = runCheck(arm, set.gains, options);
  restoreInterrupt();
  const nlohmann::json json = result.toJson();
  if (!out.empty()) {
    makeOutDir(out);
    writeFileAtomically(out + "/check.json", jsonText(json) + "\n");
    std::cerr << "check: wrote " << out << "/check.json\n";
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({20, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<CheckFlags>();
  CLI::App* sub = app.add_subcommand(
      "check", "convergence conditions (a)–(d), ρ_bound and the infinite-dwell iteration map (ρ_local)");
  addArmFlags(sub, flags->arm);
  addSamplingFlags(sub, flags->sampling);
  addUncertaintyFlags(sub, flags->uncertainty);
  addGainFlags(sub, flags->gains, false);
  sub->add_option("--qd", flags->qd, "desired link position q_d: adds the static sequence and ρ_local [rad]");
  sub->add_option("--q0", flags->q0, "Newton start of the first iteration (default q_d) [rad]");
  sub->add_option("--alpha", flags->alpha, "α, taken as an upper bound on ‖∂g/∂q‖₂ (default: computed, certified bracket; the conditions use its upper end)");
  sub->add_option("--tol", flags->tol, "static sequence stops at ‖q_d − q_i‖∞ ≤ tol (default 1e-3) [rad]");
  sub->add_option("--iterations", flags->iterations, "longest static sequence (default 100)");
  sub->add_option("--reduction", flags->reduction,
                  "a-priori iteration count: iterations for the bound to shrink the error by this factor (default 1e-3)");
  sub->add_option("--samples", flags->samples, "samples over the domain for the global gain (and α) (default 20000)");
  sub->add_option("--seed", flags->seed, "sampling seed (default 1)");
  sub->add_flag("--no-global", flags->no_global, "skip the global gain estimate");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
