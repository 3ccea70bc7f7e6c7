// computeAlpha: the methods in turn (SPEC §3), and how the bracket prints itself (SPEC §8).
#include "analysis/alpha.hpp"

#include "model/text_format.hpp"

#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "analysis/alpha_certified.hpp"
#include "analysis/alpha_objective.hpp"
#include "analysis/alpha_optimization.hpp"
#include "analysis/alpha_planar.hpp"
#include "analysis/alpha_sampling.hpp"
#include "analysis/alpha_uncertain.hpp"
#include "analysis/simulation_result.hpp"
#include "model/input_error.hpp"

namespace ejtune {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

nlohmann::json pointJson(const AlphaPoint& p) {
  return {{"lower", p.value}, {"argmax", toJsonArray(p.q)}};
}

// DIRECT-L's share: enough to see every hill of a 6-link arm, small next to the samples.
long globalEvaluations(int n) { return std::min<long>(5000, 100L * n * n); }

}  // namespace

std::unique_ptr<BoxBound> chooseBoxBound(const Arm& arm, const AlphaDomain& domain,
                                         AlphaOptions::BoxBound choice) {
  if (choice != AlphaOptions::BoxBound::enclosure && arm.planar()) return makePlanarBoxBound(*arm.planar());
  if (choice == AlphaOptions::BoxBound::planar_structure)
    throw InputError(arm.source_file.empty() ? arm.name : arm.source_file, 0, "kind",
                     "the planar α bound needs a planar arm");
  return makeEnclosureBoxBound(*arm.rigid, domain);
}

const char* toString(AlphaOptions::Method method) {
  switch (method) {
    case AlphaOptions::Method::sampling: return "sampling";
    case AlphaOptions::Method::optimization: return "optimization";
    case AlphaOptions::Method::certified: return "certified";
    case AlphaOptions::Method::all: return "all";
  }
  return "?";
}

AlphaResult computeAlpha(const Arm& arm, const AlphaOptions& options) {
  // An uncertain arm: α is the sup over q and the parameters g depends on (alpha_uncertain.hpp).
  if (options.over_uncertainty && arm.uncertainty.changesGravity()) return computeAlphaOverUncertainty(arm, options);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  if (!arm.rigid) throw std::invalid_argument("computeAlpha: the arm has no rigid-body model");
  if (options.samples < 0) throw std::invalid_argument("computeAlpha: samples must be non-negative");

  using Method = AlphaOptions::Method;
  const bool sampling = options.method == Method::sampling || options.method == Method::optimization ||
                        options.method == Method::all;
  const bool optimization = options.method == Method::optimization || options.method == Method::all;
  const bool certified = options.method == Method::certified || options.method == Method::all;

  const AlphaDomain domain = alphaDomain(arm);
  const AlphaObjective objective(*arm.rigid);
  AlphaResult result;
  result.method = toString(options.method);
  result.domain = domain.name();
  result.details = nlohmann::json::object();
  AlphaPoint best;
  std::vector<AlphaPoint> starts;

  if (sampling) {
    const SamplingOutcome s = sampleAlpha(objective, domain, options.samples, options.seed, options.sampler,
                                          std::max(options.polish_starts, 1), options.max_seconds, options.progressSink(),
                                          options.cancel);
    best = s.best;
    starts = s.leaders;
    if (static_cast<int>(starts.size()) > options.polish_starts) starts.resize(std::max(options.polish_starts, 0));
    result.details["sampling"] = pointJson(s.best);
    result.details["sampling"]["sampler"] = options.sampler == AlphaOptions::Sampler::sobol ? "sobol" : "uniform";
    result.details["sampling"]["samples"] = s.samples;
    result.details["sampling"]["seed"] = options.seed;
    result.details["sampling"]["seconds"] = s.seconds;
  }
  if (optimization && !(options.cancel != nullptr && options.cancel->load())) {
    const OptimizationOutcome o = optimizeAlpha(objective, domain, starts, globalEvaluations(domain.dof()));
    if (o.best.value > best.value) best = o.best;
    result.details["optimization"] = pointJson(o.best);
    result.details["optimization"]["global"] = {{"algorithm", "DIRECT-L"}, {"lower", o.global.value},
                                                {"argmax", toJsonArray(o.global.q)}};
    result.details["optimization"]["local"] = "L-BFGS, then BOBYQA";
    result.details["optimization"]["polishes"] = o.polishes;
    result.details["optimization"]["evaluations"] = o.evaluations;
    result.details["optimization"]["seconds"] = o.seconds;
  }
  result.upper = kInfinity;
  if (certified) {
    const auto bound = chooseBoxBound(arm, domain, options.box_bound);
    if (!bound) {
      result.stop_reason = "no bound: the model offers no enclosure of ∂g/∂q over a box";
      result.details["certified"] = {{"bound", nullptr}, {"note", result.stop_reason}};
    } else {
      CertifiedBudget budget;
      budget.relative_gap = options.relative_gap;
      budget.max_boxes = options.max_boxes;
      budget.max_seconds = std::max(0.0, options.max_seconds - elapsed());
      budget.progress = options.progressSink();
      budget.cancel = options.cancel;
      const CertifiedOutcome c = certifyAlpha(objective, domain, *bound, best, budget);
      best = c.best;
      result.upper = c.upper;
      result.certified = true;
      result.stop_reason = c.stop_reason;
      result.details["certified"] = pointJson(c.best);
      result.details["certified"]["upper"] = c.upper;
      result.details["certified"]["bound"] = bound->name();
      result.details["certified"]["stop_reason"] = c.stop_reason;
      result.details["certified"]["relative_gap"] = options.relative_gap;
      result.details["certified"]["root_bound"] = c.root_bound;
      result.details["certified"]["boxes"] = c.boxes;
      result.details["certified"]["peak_open_boxes"] = c.peak_open_boxes;
      result.details["certified"]["polishes"] = c.polishes;
      result.details["certified"]["evaluations"] = c.evaluations;
      result.details["certified"]["seconds"] = c.seconds;
    }
  }
  result.lower = best.value;
  result.argmax = best.q;
  result.evaluations = objective.evaluations() +
                       (result.details.contains("certified") && result.details["certified"].contains("boxes")
                            ? result.details["certified"]["boxes"].get<long>()
                            : 0L);
  result.seconds = elapsed();
  return result;
}

nlohmann::json AlphaResult::toJson() const {
  const auto finite = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  nlohmann::json j;
  j["lower"] = lower;
  j["upper"] = finite(upper);
  j["argmax"] = toJsonArray(argmax);
  j["method"] = method;
  j["evaluations"] = evaluations;
  j["seconds"] = seconds;
  j["certified"] = certified;
  j["width"] = finite(width());
  j["relative_width"] = finite(lower > 0 ? width() / lower : kInfinity);
  j["stop_reason"] = stop_reason.empty() ? nlohmann::json() : nlohmann::json(stop_reason);
  j["domain"] = domain;
  if (worst_case) j["worst_case"] = worst_case->toJson();
  j["details"] = details;
  return j;
}

std::string AlphaResult::briefReport() const {
  std::ostringstream s;
  s << std::setprecision(10);
  if (certified)
    s << "α ∈ [" << lower << ", " << upper << "] (width " << std::setprecision(3) << width()
      << ", relative " << (lower > 0 ? width() / lower : kInfinity) << ", " << stop_reason << ")";
  else
    s << "α ≥ " << lower << " (no certified upper bound" << (stop_reason.empty() ? "" : ": " + stop_reason)
      << ")";
  s << std::setprecision(6) << "; best α = " << lower << " at q = " << vectorText(argmax);
  return s.str();
}

std::string AlphaResult::fullReport() const {
  std::ostringstream s;
  s << briefReport() << "\n";
  s << "  method " << method << ", domain " << domain << ", " << evaluations << " evaluations, "
    << seconds << " s\n";
  s << std::setprecision(10);
  if (details.contains("sampling")) {
    const auto& d = details["sampling"];
    s << "  sampling:     " << d["samples"].get<long>() << " " << d["sampler"].get<std::string>()
      << " samples (seed " << d["seed"].get<std::uint64_t>() << "): " << d["lower"].get<double>() << "\n";
  }
  if (details.contains("optimization")) {
    const auto& d = details["optimization"];
    s << "  optimization: DIRECT-L " << d["global"]["lower"].get<double>() << ", after "
      << d["polishes"].get<int>() << " polishes " << d["lower"].get<double>() << " ("
      << d["evaluations"].get<long>() << " evaluations)\n";
  }
  if (details.contains("uncertainty")) {
    const auto& d = details["uncertainty"];
    s << "  over the uncertainty: sup over q and " << d["vertex_count"].get<long>()
      << " parameter vertices (convexity of ‖·‖₂ in the affine ∂g/∂q); " << d["searched"].get<int>()
      << " searched, " << d["settled_by_root_bound"].get<int>() << " settled by their root bound, "
      << d["branch_and_bound"].get<int>() << " branched\n";
    if (worst_case) {
      s << "  worst case: payload " << worst_case->payload_mass << " kg, link mass scale "
        << vectorText(worst_case->mass_scale) << "; the method lines below are from the search of the best vertex searched\n";
    }
  }
  if (details.contains("certified")) {
    const auto& d = details["certified"];
    if (d["bound"].is_null())
      s << "  certified:    " << d["note"].get<std::string>() << "\n";
    else
      s << "  certified:    " << d["bound"].get<std::string>() << " bound, " << d["boxes"].get<long>()
        << " boxes, [" << d["lower"].get<double>() << ", " << d["upper"].get<double>() << "], "
        << d["stop_reason"].get<std::string>() << " (relative gap " << d["relative_gap"].get<double>()
        << ")\n";
  }
  return s.str();
}

}  // namespace ejtune
