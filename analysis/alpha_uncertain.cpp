#include "analysis/alpha_uncertain.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "analysis/alpha_certified.hpp"
#include "analysis/alpha_objective.hpp"
#include "analysis/alpha_sampling.hpp"
#include "analysis/simulation_result.hpp"  // toJsonArray
#include "model/uncertain_plant.hpp"

namespace ejtune {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Vertices listed one by one in details["uncertainty"]["vertices"] (2^(N+1) of a 7-joint arm
// would be 256 entries; the counts and the worst case are always there).
constexpr size_t kMaxListedVertices = 64;

struct VertexOutcome {
  double root_bound = kInfinity;  ///< proven bound of α(v) over the whole domain (one box)
  double lower = 0.0;             ///< best f found on this plant (0: not searched, or nothing above the lower end)
  double upper = kInfinity;       ///< proven bound of max(α(v), the lower end when it was searched)
  std::string settled;            ///< "searched", "root bound below the lower end", "branch and bound"
  std::string stop_reason;
};

}  // namespace

AlphaResult computeAlphaOverUncertainty(const Arm& arm, const AlphaOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  const std::vector<PlantParameters> vertices = gravityParameterVertices(arm);
  const size_t count = vertices.size();
  std::vector<Arm> plants;
  plants.reserve(count);
  for (const PlantParameters& v : vertices) plants.push_back(plantFor(arm, v));
  const AlphaDomain domain = alphaDomain(arm);
  const bool certified = options.method == AlphaOptions::Method::certified || options.method == AlphaOptions::Method::all;

  AlphaOptions per_plant = options;
  per_plant.over_uncertainty = false;  // the plants are concrete; this also ends the recursion

  std::vector<VertexOutcome> outcome(count);
  std::vector<size_t> order(count);
  std::iota(order.begin(), order.end(), size_t{0});
  AlphaResult result;
  AlphaPoint best;
  size_t best_vertex = 0;
  double upper = 0.0;
  long evaluations = 0;
  bool all_closed = true;
  std::string budget_reason;

  // Root bounds, to order the vertices and to settle those that cannot bind.
  std::vector<std::unique_ptr<BoxBound>> bounds(count);
  if (certified) {
    for (size_t v = 0; v < count; ++v) {
      bounds[v] = chooseBoxBound(plants[v], domain, options.box_bound);
      if (!bounds[v]) continue;
      VecN candidate(domain.dof());
      outcome[v].root_bound = bounds[v]->bound(domain.lower, domain.upper, candidate);
      ++evaluations;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return outcome[a].root_bound > outcome[b].root_bound; });
  }
  const bool with_bounds = certified && std::all_of(bounds.begin(), bounds.end(), [](const auto& b) { return bool(b); });
  // How many vertices will need a search of their own: those whose root bound is above a quick
  // lower estimate of the first one (a few samples). The first vertex's time share follows, so
  // that a payload range whose light end is settled by its root bound leaves the whole budget to
  // the heavy end.
  size_t expected_searches = count;
  if (with_bounds && count > 1) {
    const AlphaObjective objective(*plants[order[0]].rigid);
    const SamplingOutcome quick = sampleAlpha(objective, domain, std::min<long>(options.samples, 2000), options.seed,
                                              options.sampler, 1);
    evaluations += quick.samples;
    expected_searches = 1;
    for (size_t rank = 1; rank < count; ++rank) expected_searches += outcome[order[rank]].root_bound > quick.best.value;
  }

  for (size_t rank = 0; rank < count; ++rank) {
    const size_t v = order[rank];
    VertexOutcome& o = outcome[v];
    // Time: the first vertex gets its share of the searches expected, the others share what is
    // left equally.
    const double left = std::max(0.0, options.max_seconds - elapsed());
    size_t pending = 0;  // this and the later vertices that the lower end does not settle
    for (size_t later = rank; later < count; ++later) pending += outcome[order[later]].root_bound > best.value;
    const double share = rank == 0 ? left / static_cast<double>(expected_searches)
                                   : left / static_cast<double>(std::max<size_t>(pending, 1));
    if (rank == 0 || !with_bounds) {
      AlphaOptions o_options = per_plant;
      o_options.max_seconds = std::max(share, 1e-3);
      const AlphaResult r = computeAlpha(plants[v], o_options);
      evaluations += r.evaluations;
      o.lower = r.lower;
      o.upper = r.upper;
      o.settled = "searched";
      o.stop_reason = r.stop_reason;
      if (r.certified && r.stop_reason != "gap reached") all_closed = false, budget_reason = r.stop_reason;
      if (r.lower > best.value || best.q.size() == 0) {
        best = {r.lower, r.argmax}, best_vertex = v;
        result.details = r.details;  // the methods' own numbers, from the best vertex searched
        result.domain = r.domain;
      }
      upper = std::max(upper, r.upper);
      continue;
    }
    if (o.root_bound <= best.value) {  // α(v) ≤ root bound ≤ the lower end: v cannot raise it
      o.upper = o.root_bound;
      o.settled = "root bound below the lower end";
      continue;
    }
    const AlphaObjective objective(*plants[v].rigid);
    CertifiedBudget budget;
    budget.relative_gap = options.relative_gap;
    budget.max_boxes = options.max_boxes;
    budget.max_seconds = share;
    budget.progress = options.progressSink();
    budget.cancel = options.cancel;
    const CertifiedOutcome c = certifyAlpha(objective, domain, *bounds[v], best, budget);
    evaluations += c.evaluations + c.boxes;
    o.upper = c.upper;
    o.lower = c.best.value > best.value ? c.best.value : 0.0;  // 0: nothing found above the start
    o.settled = "branch and bound";
    o.stop_reason = c.stop_reason;
    if (c.stop_reason != "gap reached") all_closed = false, budget_reason = c.stop_reason;
    if (c.best.value > best.value) best = c.best, best_vertex = v;  // found on plant v (it beat the start)
    upper = std::max(upper, c.upper);
  }

  result.method = toString(options.method);
  if (result.domain.empty()) result.domain = domain.name();
  result.lower = best.value;
  result.argmax = best.q;
  result.certified = certified && std::isfinite(upper);
  result.upper = result.certified ? std::max(upper, best.value) : kInfinity;
  result.worst_case = vertices[best_vertex];
  if (result.certified)
    result.stop_reason = all_closed || result.upper - result.lower <= options.relative_gap * result.lower
                             ? "gap reached"
                             : budget_reason;
  result.evaluations = evaluations;

  nlohmann::json listed = nlohmann::json::array();
  int searched = 0, settled_by_root = 0, branched = 0;
  for (size_t rank = 0; rank < count; ++rank) {
    const size_t v = order[rank];
    const VertexOutcome& o = outcome[v];
    searched += o.settled == "searched";
    settled_by_root += o.settled == "root bound below the lower end";
    branched += o.settled == "branch and bound";
    if (listed.size() < kMaxListedVertices) {
      nlohmann::json e = vertices[v].toJson();
      e["root_bound"] = std::isfinite(o.root_bound) ? nlohmann::json(o.root_bound) : nlohmann::json();
      e["upper"] = std::isfinite(o.upper) ? nlohmann::json(o.upper) : nlohmann::json();
      e["lower"] = o.lower > 0.0 ? nlohmann::json(o.lower) : nlohmann::json();
      e["settled"] = o.settled;
      listed.push_back(e);
    }
  }
  nlohmann::json parameters = arm.uncertainty.toJson();
  if (arm.uncertainty.payload) parameters["payload"]["at"] = toJsonArray(payloadPosition(arm));
  result.details["uncertainty"] = {
      {"property",
       "∂g/∂q is affine in the payload mass and the link mass factors and ‖·‖₂ is convex, so the sup over "
       "the parameter box is attained at a vertex: α = max over the vertices of α(plant)"},
      {"parameters", parameters},
      {"vertex_count", count},
      {"searched", searched},
      {"settled_by_root_bound", settled_by_root},
      {"branch_and_bound", branched},
      {"worst_case", vertices[best_vertex].toJson()},
      {"vertices", listed}};
  result.seconds = elapsed();
  return result;
}

}  // namespace ejtune
