// α (SPEC §3): time and bracket width per arm and method, against the seed report's method
// (20 000 uniform random samples, a lower bound only). Counters: lower, upper (inf when not
// certified), relative width (upper − lower)/lower, and `short` = (α − lower)/α, how far the
// lower bound falls below α (α: the certified run's lower bound at rtol 1e-9).
#include <benchmark/benchmark.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "analysis/alpha.hpp"
#include "model/arm_file.hpp"

namespace ejtune {
namespace {

const std::vector<std::string> kArms = {
    "arms/seed-3r.yaml",          "tests/data/4r-offaxis.yaml",        "tests/data/6r.yaml",
    "tests/data/seed-3r-limits.yaml", "tests/data/4r-offaxis-limits.yaml", "tests/data/5r-offaxis-limits.yaml",
    "tests/data/6r-limits.yaml"};

Arm loadBenchArm(const std::string& file) { return loadArmFile(std::string(EJTUNE_SOURCE_DIR) + "/" + file); }

struct Variant {
  std::string name;
  AlphaOptions options;
};

std::vector<Variant> variants() {
  std::vector<Variant> v;
  AlphaOptions seed;  // the seed report: random sampling, 20 000 configurations
  seed.method = AlphaOptions::Method::sampling;
  seed.sampler = AlphaOptions::Sampler::uniform;
  seed.samples = 20000;
  v.push_back({"seed_random_20000", seed});
  AlphaOptions sobol = seed;
  sobol.sampler = AlphaOptions::Sampler::sobol;
  v.push_back({"sobol_20000", sobol});
  AlphaOptions optimization = sobol;
  optimization.method = AlphaOptions::Method::optimization;
  v.push_back({"optimization", optimization});
  for (double gap : {1e-3, 1e-9}) {
    AlphaOptions certified;
    certified.method = AlphaOptions::Method::certified;
    certified.relative_gap = gap;
    v.push_back({gap == 1e-3 ? "certified_1e-3" : "certified_1e-9", certified});
  }
  AlphaOptions enclosure;
  enclosure.method = AlphaOptions::Method::certified;
  enclosure.relative_gap = 1e-3;
  enclosure.box_bound = AlphaOptions::BoxBound::enclosure;
  enclosure.max_seconds = 10;
  v.push_back({"generic_enclosure_1e-3", enclosure});
  v.push_back({"all_default", AlphaOptions{}});
  return v;
}

double referenceAlpha(const Arm& arm) {
  AlphaOptions o;
  o.method = AlphaOptions::Method::certified;
  return computeAlpha(arm, o).lower;
}

void runAlpha(benchmark::State& state, const Arm& arm, const AlphaOptions& options, double alpha) {
  AlphaResult r;
  for (auto _ : state) {
    r = computeAlpha(arm, options);
    benchmark::ClobberMemory();  // (DoNotOptimize on a double member miscompiles here: "+r" on a GP register)
  }
  state.counters["lower"] = r.lower;
  state.counters["upper"] = r.upper;
  state.counters["rel_width"] = r.certified ? (r.upper - r.lower) / r.lower : std::numeric_limits<double>::infinity();
  state.counters["short"] = (alpha - r.lower) / alpha;
  state.counters["evals"] = static_cast<double>(r.evaluations);
  state.SetLabel(r.stop_reason);
}

const bool registered = [] {
  for (const auto& file : kArms) {
    const Arm arm = loadBenchArm(file);
    const double alpha = referenceAlpha(arm);
    const std::string name = arm.name;
    for (const auto& v : variants()) {
      benchmark::RegisterBenchmark(("alpha/" + name + "/" + v.name).c_str(),
                                   [arm, v, alpha](benchmark::State& s) { runAlpha(s, arm, v.options, alpha); })
          ->Unit(benchmark::kMillisecond)
          ->MeasureProcessCPUTime()
          ->MinTime(0.2);
    }
  }
  return true;
}();

}  // namespace
}  // namespace ejtune
