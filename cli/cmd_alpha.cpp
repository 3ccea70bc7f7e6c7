// ejtune alpha: the α bracket of an arm over its domain (SPEC §3, §8).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "analysis/alpha.hpp"
#include "cli/common.hpp"
#include "model/input_error.hpp"
#include "model/json_text.hpp"
#include "model/output_file.hpp"

namespace ejtune::cli {
namespace {

struct AlphaFlags {
  ArmFlags arm;
  UncertaintyFlags uncertainty;
  OutputFlags output;
  std::string method = "all", samples, seed, sampler, rtol, max_seconds, max_boxes, bound;
  ProgressFlags progress;
};

// Budgets: more samples than this is memory for nothing (the optimizer polishes the best ones),
// and the time budget ends every method with the bracket reached so far.
constexpr double kMostSamples = 1e8;
constexpr double kLongestSeconds = 3600.0;

// A count flag: a `pi`-free expression such as 20000 or 2e4 that is a non-negative integer.
long parseCount(const std::string& text, const std::string& flag, double largest) {
  const double x = parseScalarFlag(text, flag);
  if (!(x >= 0) || x != std::floor(x))
    throw InputError(flag, 0, flag, "must be a non-negative integer, not '" + text + "'");
  if (x > largest) {
    char most[32];
    std::snprintf(most, sizeof most, "%g", largest);
    throw InputError(flag, 0, flag, std::string("must be at most ") + most + ", not '" + text + "'");
  }
  return static_cast<long>(x);
}

AlphaOptions parseOptions(const AlphaFlags& f) {
  AlphaOptions o;
  if (f.method == "sampling") o.method = AlphaOptions::Method::sampling;
  else if (f.method == "optimization") o.method = AlphaOptions::Method::optimization;
  else if (f.method == "certified") o.method = AlphaOptions::Method::certified;
  else if (f.method == "all") o.method = AlphaOptions::Method::all;
  else throw InputError("--method", 0, "--method", "must be sampling, optimization, certified or all, not '" + f.method + "'");
  if (!f.samples.empty()) o.samples = parseCount(f.samples, "--samples", kMostSamples);
  if (!f.seed.empty()) o.seed = static_cast<std::uint64_t>(parseCount(f.seed, "--seed", 9e15));
  if (f.sampler == "uniform") o.sampler = AlphaOptions::Sampler::uniform;
  else if (f.sampler.empty() || f.sampler == "sobol") o.sampler = AlphaOptions::Sampler::sobol;
  else throw InputError("--sampler", 0, "--sampler", "must be sobol or uniform, not '" + f.sampler + "'");
  if (!f.rtol.empty()) {
    o.relative_gap = parseScalarFlag(f.rtol, "--rtol");
    if (!(o.relative_gap >= 0)) throw InputError("--rtol", 0, "--rtol", "must be non-negative");
  }
  o.max_seconds = positiveScalarFlag(f.max_seconds, "--max-seconds", o.max_seconds);
  if (o.max_seconds > kLongestSeconds) {
    std::cerr << "alpha: note: --max-seconds " << o.max_seconds << " clamped to " << kLongestSeconds
              << " s (one hour); the bracket reached by then is reported\n";
    o.max_seconds = kLongestSeconds;
  }
  if (!f.max_boxes.empty()) o.max_boxes = parseCount(f.max_boxes, "--max-boxes", 1e15);
  if (f.bound == "planar") o.box_bound = AlphaOptions::BoxBound::planar_structure;
  else if (f.bound == "enclosure") o.box_bound = AlphaOptions::BoxBound::enclosure;
  else if (!f.bound.empty() && f.bound != "auto")
    throw InputError("--bound", 0, "--bound", "must be auto, planar or enclosure, not '" + f.bound + "'");
  o.progress = f.progress.show(true);
  o.on_progress = stderrLines();
  if (const auto problem = o.problem()) throw flagError(*problem);  // AlphaOptions' rules
  return o;
}

int run(const AlphaFlags& f) {
  Arm arm = loadArm(f.arm);  // --stiffness is accepted and checked, α does not depend on K
  applyUncertaintyFlags(f.uncertainty, arm);  // nor on the stiffness tolerance
  const AlphaOptions options = parseOptions(f);
  if (options.box_bound == AlphaOptions::BoxBound::planar_structure && !arm.planar())
    throw InputError("--bound", 0, "--bound", "planar needs a planar arm");
  const std::string out = checkOutDir(f.output);
  endRunOnInterrupt("alpha", f.output, "before the bracket was final; nothing was written (--max-seconds ends it early "
                                       "with the bracket reached)");
  const AlphaResult result = computeAlpha(arm, options);
  restoreInterrupt();
  const nlohmann::json json = {{"alpha", result.toJson()}};
  if (!out.empty()) {
    makeOutDir(out);
    writeFileAtomically(out + "/alpha.json", jsonText(json) + "\n");
  }
  emit(f.output, json, result.fullReport());
  return kSuccess;
}

const Registrar registrar({10, [](CLI::App& app) -> std::function<int()> {
  auto flags = std::make_shared<AlphaFlags>();
  CLI::App* sub = app.add_subcommand("alpha", "bracket α = max ‖∂g/∂q‖₂ over the joint domain");
  addArmFlags(sub, flags->arm);
  addUncertaintyFlags(sub, flags->uncertainty);
  sub->add_option("--method", flags->method, "sampling|optimization|certified|all (default all)");
  sub->add_option("--samples", flags->samples, "sampling: number of configurations (default 20000)");
  sub->add_option("--seed", flags->seed, "sampling seed (default 1)");
  sub->add_option("--sampler", flags->sampler, "sobol|uniform (default sobol)");
  sub->add_option("--rtol", flags->rtol, "certified: stop when upper − lower ≤ rtol·lower (default 1e-9)");
  sub->add_option("--max-seconds", flags->max_seconds, "time budget [s] (default 8; the bracket reached by then is reported)");
  sub->add_option("--max-boxes", flags->max_boxes, "certified: branch-and-bound budget (default 2e6)");
  sub->add_option("--bound", flags->bound, "certified box bound: auto|planar|enclosure (default auto)");
  addProgressFlags(sub, flags->progress);
  addOutputFlags(sub, flags->output);
  return [flags] { return run(*flags); };
}});

}  // namespace
}  // namespace ejtune::cli
