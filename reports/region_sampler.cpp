#include "reports/region_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <array>
#include <set>

#include "reports/region_geometry.hpp"
#include "parallel/task_executor.hpp"

namespace ejtune {
namespace {

bool disagree(const Margins& a, const Margins& b) {
  for (size_t k = 0; k < a.size() && k < b.size(); ++k)
    if ((a[k] > 0.0) != (b[k] > 0.0)) return true;
  return false;
}

// The lattice point that splits edge (pa, pb): the one nearest its middle, or, when that one is
// sampled, the unsampled lattice point along it nearest the middle; none once every lattice point
// along the edge is sampled.
std::optional<LatticeIndex> splitPoint(LatticeIndex pa, LatticeIndex pb, const std::map<LatticeIndex, Margins>& samples) {
  const int extent = std::max(std::abs(pa.i - pb.i), std::abs(pa.j - pb.j));
  auto along = [&](double t) {
    return LatticeIndex{static_cast<int>(std::lround(pa.i + t * (pb.i - pa.i))),
                        static_cast<int>(std::lround(pa.j + t * (pb.j - pa.j)))};
  };
  const LatticeIndex mid = along(0.5);
  if (!samples.count(mid)) return mid;
  std::optional<LatticeIndex> pick;
  double best = 2.0;
  for (int k = 1; k < extent; ++k) {
    const double t = double(k) / extent;
    const LatticeIndex p = along(t);
    if (!samples.count(p) && std::abs(t - 0.5) < best) best = std::abs(t - 0.5), pick = p;
  }
  return pick;
}

int extent(LatticeIndex a, LatticeIndex b) { return std::max(std::abs(a.i - b.i), std::abs(a.j - b.j)); }

struct Triangulated {
  std::vector<LatticeIndex> index;
  std::vector<const Margins*> margins;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<int, 2>> edges;
};

Triangulated triangulate(const std::map<LatticeIndex, Margins>& samples) {
  Triangulated t;
  std::vector<Point2> points;
  for (const auto& [p, m] : samples) {
    t.index.push_back(p);
    points.push_back({double(p.i), double(p.j)});
    t.margins.push_back(&m);
  }
  if (points.size() < 3) return t;
  const DelaunayMesh mesh(points);
  t.triangles = mesh.triangles();
  t.edges = mesh.edges();
  return t;
}

}  // namespace

std::vector<LatticeIndex> coarseLattice(int resolution, int coarse) {
  coarse = std::clamp(coarse, 2, resolution);
  std::set<int> ticks;
  for (int k = 0; k < coarse; ++k)
    ticks.insert(static_cast<int>(std::lround(double(k) * (resolution - 1) / (coarse - 1))));
  std::vector<LatticeIndex> out;
  for (int i : ticks)
    for (int j : ticks) out.push_back({i, j});
  return out;
}

std::vector<LatticeIndex> refinementPoints(const std::map<LatticeIndex, Margins>& samples, bool whole_triangles) {
  const Triangulated t = triangulate(samples);
  std::set<LatticeIndex> out;
  auto split = [&](int a, int b) {
    if (extent(t.index[a], t.index[b]) <= 1) return;
    if (auto p = splitPoint(t.index[a], t.index[b], samples)) out.insert(*p);
  };
  if (whole_triangles) {
    for (const auto& tri : t.triangles) {
      const Margins &m0 = *t.margins[tri[0]], &m1 = *t.margins[tri[1]], &m2 = *t.margins[tri[2]];
      if (!disagree(m0, m1) && !disagree(m1, m2) && !disagree(m0, m2)) continue;
      split(tri[0], tri[1]), split(tri[1], tri[2]), split(tri[2], tri[0]);
    }
  } else {
    for (const auto& [a, b] : t.edges)
      if (disagree(*t.margins[a], *t.margins[b])) split(a, b);
  }
  return {out.begin(), out.end()};
}

int unresolvedEdges(const std::map<LatticeIndex, Margins>& samples) {
  const Triangulated t = triangulate(samples);
  int count = 0;
  for (const auto& [a, b] : t.edges)
    if (extent(t.index[a], t.index[b]) > 1 && disagree(*t.margins[a], *t.margins[b]) &&
        !splitPoint(t.index[a], t.index[b], samples))
      ++count;
  return count;
}

SamplerResult sampleAdaptively(const SamplerOptions& options, const PointEvaluator& evaluate,
                               const std::map<LatticeIndex, Margins>& known,
                               const std::function<void(const SamplerProgress&)>& progress) {
  ThreadPool pool(static_cast<unsigned>(std::max(1, options.threads)), options.on_note);
  TaskExecutor executor(pool, nullptr);
  executor.cancel = options.cancel;
  const TaskCodec<Margins> local;  // one process: nothing crosses
  return sampleAdaptively(
      options,
      [&](const std::vector<LatticeIndex>& points, const std::function<void(std::size_t, const Margins&)>& finished,
          bool& interrupted) {
        return executor.run<Margins>(
            points.size(), [&](std::size_t k) { return evaluate(points[k]); }, local, finished, &interrupted);
      },
      known, progress);
}

SamplerResult sampleAdaptively(const SamplerOptions& options, const RoundEvaluator& evaluate_round,
                               const std::map<LatticeIndex, Margins>& known,
                               const std::function<void(const SamplerProgress&)>& progress) {
  SamplerResult result;
  SamplerProgress state;

  std::vector<LatticeIndex> round = coarseLattice(options.resolution, options.coarse);
  while (!round.empty()) {
    // Known points cost nothing; the rest are evaluated.
    std::vector<LatticeIndex> todo;
    for (const LatticeIndex& p : round) {
      auto hit = known.find(p);
      if (hit != known.end()) {
        result.samples[p] = hit->second;
        ++result.reused;
      } else {
        todo.push_back(p);
      }
    }
    state.round_size = static_cast<int>(todo.size());
    state.round_finished = 0;
    bool interrupted = false;
    const std::vector<std::optional<Margins>> margins = evaluate_round(
        todo,
        [&](std::size_t, const Margins&) {
          ++state.finished, ++state.round_finished;
          if (progress) progress(state);
        },
        interrupted);
    for (std::size_t k = 0; k < todo.size(); ++k)
      if (margins[k]) {
        result.samples[todo[k]] = *margins[k];
        ++result.evaluated;
      }
    if (interrupted) {
      result.interrupted = true;
      break;
    }
    round = refinementPoints(result.samples, options.split_boundary_triangles);
    if (options.max_points > 0 && result.samples.size() + round.size() > options.max_points) {
      result.budget_reached = true;
      break;
    }
    if (!round.empty()) ++result.rounds, ++state.round;
  }
  return result;
}

}  // namespace ejtune
