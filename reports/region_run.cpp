// runRegion: the two sampling stages, then the regions (see region_report.hpp).
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <set>

#include "reports/region_cost.hpp"
#include "reports/region_report.hpp"

namespace ejtune {
namespace {

std::optional<double> optionalNumber(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return std::nullopt;
  return j[key].get<double>();
}

// A verdict's region from the points that carry it: Delaunay in lattice coordinates (so that both
// axes weigh the same), marching triangles on the margin, then scaled to axis units.
VerdictRegion regionOf(const std::vector<RegionSample>& samples, const RegionAxis& x, const RegionAxis& y,
                       int resolution, const std::function<std::optional<double>(const RegionSample&)>& margin,
                       PlaneRegion& lattice_region) {
  VerdictRegion out;
  std::vector<Point2> points;
  std::vector<double> f;
  for (const auto& s : samples)
    if (auto m = margin(s)) {
      points.push_back({double(s.index.i), double(s.index.j)});
      f.push_back(*m);
      out.inside += *m > 0.0;
    }
  out.samples = static_cast<int>(points.size());
  out.evaluated = out.samples > 0;
  lattice_region = PlaneRegion{};
  if (points.size() < 3) return out;
  lattice_region = positiveRegion(points, DelaunayMesh(points).triangles(), f);
  const double hx = (x.hi - x.lo) / (resolution - 1), hy = (y.hi - y.lo) / (resolution - 1);
  auto toAxis = [&](const Ring& ring) {
    Ring r;
    for (const Point2& p : ring) r.push_back({x.lo + hx * p.x, y.lo + hy * p.y});
    return r;
  };
  for (const auto& part : lattice_region.polygons) {
    PolygonWithHoles q;
    q.outer = toAxis(part.outer);
    for (const auto& h : part.holes) q.holes.push_back(toAxis(h));
    out.region.polygons.push_back(std::move(q));
  }
  out.area = lattice_region.area * hx * hy;
  out.fraction = out.area / ((x.hi - x.lo) * (y.hi - y.lo));
  return out;
}

}  // namespace

nlohmann::json TheoryVerdict::toJson() const {
  return {{"holds", holds}, {"margin", margin}, {"gamma", gamma}, {"rho_bound", rho_bound}};
}

nlohmann::json StaticVerdict::toJson() const {
  return {{"contracts", contracts}, {"rho_local", std::isfinite(rho_local) ? nlohmann::json(rho_local) : nlohmann::json()},
          {"margin", margin}};
}

nlohmann::json RegionSample::toJson() const {
  nlohmann::json j = {{"i", index.i}, {"j", index.j}, {"x", x}, {"y", y}};
  if (theory) j["theory"] = theory->toJson();
  if (static_map) j["static"] = static_map->toJson();
  if (simulated) j["simulated"] = simulated->toJson();
  return j;
}

RegionSample RegionSample::fromJson(const nlohmann::json& j) {
  RegionSample s;
  s.index = {j.at("i").get<int>(), j.at("j").get<int>()};
  s.x = j.at("x").get<double>();
  s.y = j.at("y").get<double>();
  if (j.contains("theory")) {
    const auto& t = j["theory"];
    s.theory = TheoryVerdict{t.at("holds").get<bool>(), t.at("margin").get<double>(), t.at("gamma").get<double>(),
                             t.at("rho_bound").get<double>()};
  }
  if (j.contains("static")) {
    const auto& t = j["static"];
    StaticVerdict v;
    v.contracts = t.at("contracts").get<bool>();
    v.rho_local = optionalNumber(t, "rho_local").value_or(INFINITY);
    v.margin = t.at("margin").get<double>();
    s.static_map = v;
  }
  if (j.contains("simulated")) {
    const auto& t = j["simulated"];
    SimulatedVerdict v;
    v.converged = t.at("converged").get<bool>();
    v.diverged = t.at("diverged").get<bool>();
    v.convergence_time = optionalNumber(t, "convergence_time");
    v.iterations = t.at("iterations").get<long>();
    v.updates = t.at("updates").get<long>();
    v.final_error = t.at("final_error").get<double>();
    v.tail_error = t.at("tail_error").get<double>();
    v.margin = t.at("margin").get<double>();
    v.seconds = t.value("seconds", 0.0);
    s.simulated = v;
  }
  return s;
}

void buildRegions(RegionResult& r) {
  PlaneRegion theory, statics, simulated;
  r.theory = regionOf(r.samples, r.x, r.y, r.resolution,
                      [](const RegionSample& s) { return s.theory ? std::optional(s.theory->margin) : std::nullopt; },
                      theory);
  r.static_map = regionOf(
      r.samples, r.x, r.y, r.resolution,
      [](const RegionSample& s) { return s.static_map ? std::optional(s.static_map->margin) : std::nullopt; }, statics);
  r.simulated = regionOf(
      r.samples, r.x, r.y, r.resolution,
      [](const RegionSample& s) { return s.simulated ? std::optional(s.simulated->margin) : std::nullopt; }, simulated);
  const double cell = (r.x.hi - r.x.lo) / (r.resolution - 1) * (r.y.hi - r.y.lo) / (r.resolution - 1);
  r.domain_area = (r.x.hi - r.x.lo) * (r.y.hi - r.y.lo);
  r.theory_simulated = intersectionArea(theory, simulated) * cell;
  r.static_simulated = intersectionArea(statics, simulated) * cell;
  r.theory_static = intersectionArea(theory, statics) * cell;
}

TaskCodec<RegionSample> regionSampleCodec() {
  return {[](const RegionSample& s) {
            const std::vector<std::uint8_t> bytes = nlohmann::json::to_msgpack(s.toJson());
            return std::string(bytes.begin(), bytes.end());
          },
          [](const std::string& bytes) { return RegionSample::fromJson(nlohmann::json::from_msgpack(bytes)); }};
}

RegionResult runRegion(const RegionBase& base, const RegionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  checkRegionCost(base, options);
  RegionResult result;
  result.x = options.x;
  result.y = options.y;
  result.resolution = options.resolution;
  result.coarse = options.coarse;
  result.full_grid = options.resolution * options.resolution;
  const int R = options.resolution;

  std::mutex lock;
  std::map<LatticeIndex, RegionSample> cache;
  for (const RegionSample& s : options.resumed) {
    RegionSample& c = cache[s.index];
    c.index = s.index, c.x = s.x, c.y = s.y;
    if (s.theory) c.theory = s.theory;
    if (s.static_map) c.static_map = s.static_map;
    if (s.simulated) c.simulated = s.simulated;
  }
  const bool want_theory = static_cast<bool>(options.theory), want_static = static_cast<bool>(options.static_map);
  auto settingAt = [&](LatticeIndex p) {
    return applyAxes(base, options.x, options.x.at(p.i, R), options.y, options.y.at(p.j, R));
  };
  auto hasCheap = [&](const RegionSample& s) { return (!want_theory || s.theory) && (!want_static || s.static_map); };
  auto cheapMargins = [&](const RegionSample& s) {
    Margins m;
    if (want_theory) m.push_back(s.theory->margin);
    if (want_static) m.push_back(s.static_map->margin);
    return m;
  };
  // The sample at p as far as it is known, with whatever cheap verdict it still lacks computed
  // (outside the lock: they may take milliseconds).
  auto withCheap = [&](LatticeIndex p) {
    RegionSample s;
    {
      std::lock_guard<std::mutex> guard(lock);
      if (auto hit = cache.find(p); hit != cache.end()) s = hit->second;
    }
    s.index = p, s.x = options.x.at(p.i, R), s.y = options.y.at(p.j, R);
    const RegionSetting setting = settingAt(p);
    if (want_theory && !s.theory) s.theory = options.theory(setting);
    if (want_static && !s.static_map) s.static_map = options.static_map(setting);
    return s;
  };
  std::set<LatticeIndex> asked;

  // Each round's points as executor tasks: a task computes its sample; rank 0 journals each as it
  // arrives; every rank then has the round's samples, in order, for its cache.
  std::optional<ThreadPool> own_pool;
  std::optional<TaskExecutor> own_executor;
  TaskExecutor* executor = options.executor;
  if (executor == nullptr) {
    own_pool.emplace(static_cast<unsigned>(std::max(1, options.threads)), options.on_note);
    own_executor.emplace(*own_pool, nullptr);
    own_executor->cancel = options.cancel;
    executor = &*own_executor;
  }
  const TaskCodec<RegionSample> codec = regionSampleCodec();
  auto roundOf = [&](const std::function<std::optional<RegionSample>(LatticeIndex)>& compute,
                     const std::function<Margins(const RegionSample&)>& margins_of) -> RoundEvaluator {
    return [&, compute, margins_of](const std::vector<LatticeIndex>& points,
                                    const std::function<void(std::size_t, const Margins&)>& finished,
                                    bool& interrupted) {
      const std::vector<std::optional<RegionSample>> samples = executor->run<RegionSample>(
          points.size(), [&](std::size_t k) { return compute(points[k]); }, codec,
          [&](std::size_t k, const RegionSample& s) {
            if (options.on_sample) options.on_sample(s);
            finished(k, margins_of(s));
          },
          &interrupted);
      std::vector<std::optional<Margins>> out(points.size());
      std::lock_guard<std::mutex> guard(lock);
      for (std::size_t k = 0; k < points.size(); ++k)
        if (samples[k]) {
          cache[samples[k]->index] = *samples[k];
          out[k] = margins_of(*samples[k]);
        }
      return out;
    };
  };

  SamplerOptions sampler;
  sampler.resolution = R;
  sampler.coarse = options.coarse;
  sampler.threads = options.threads;
  sampler.cancel = options.cancel;
  sampler.on_note = options.on_note;
  sampler.split_boundary_triangles = options.split_boundary_triangles;
  sampler.max_points = kMaxRegionPoints;

  if (want_theory || want_static) {
    std::map<LatticeIndex, Margins> known;
    for (const auto& [p, s] : cache)
      if (hasCheap(s)) known[p] = cheapMargins(s);
    const SamplerResult a = sampleAdaptively(
        sampler, roundOf([&](LatticeIndex p) -> std::optional<RegionSample> { return withCheap(p); }, cheapMargins),
        known, [&](const SamplerProgress& pr) { if (options.progress) options.progress("conditions", pr); });
    for (const auto& [p, m] : a.samples) asked.insert(p);
    result.rounds_cheap = a.rounds;
    result.point_budget_reached = a.budget_reached;
    result.unresolved_edges += unresolvedEdges(a.samples);
    result.interrupted = a.interrupted;
  }

  if (options.simulated && !result.interrupted) {
    std::map<LatticeIndex, Margins> known;
    for (const auto& [p, s] : cache)
      if (s.simulated) known[p] = {s.simulated->margin};
    const SamplerResult b = sampleAdaptively(
        sampler,
        roundOf(
            [&](LatticeIndex p) -> std::optional<RegionSample> {
              RegionSample s = withCheap(p);
              auto v = simulatedVerdict(base, settingAt(p), options.cancel);
              if (!v) return std::nullopt;
              s.simulated = *v;
              return s;
            },
            [](const RegionSample& s) { return Margins{s.simulated->margin}; }),
        known, [&](const SamplerProgress& pr) { if (options.progress) options.progress("simulations", pr); });
    for (const auto& [p, m] : b.samples) asked.insert(p);
    result.rounds_simulated = b.rounds;
    result.point_budget_reached = result.point_budget_reached || b.budget_reached;
    result.simulations_run = b.evaluated;
    result.simulations_reused = b.reused;
    result.interrupted = b.interrupted;
    result.unresolved_edges += unresolvedEdges(b.samples);
  }

  for (const LatticeIndex& p : asked) {
    const RegionSample& s = cache[p];
    result.samples.push_back(s);
    if (s.simulated) {
      ++result.simulations;
      result.simulation_seconds += s.simulated->seconds;
    }
    if (hasCheap(s) && (want_theory || want_static)) ++result.cheap_points;
  }
  if (!result.interrupted) buildRegions(result);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ejtune
