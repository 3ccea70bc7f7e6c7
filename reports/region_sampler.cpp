#include "reports/region_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>

#include "reports/region_geometry.hpp"

namespace ejtune {
namespace {

bool disagree(const Margins& a, const Margins& b) {
  for (size_t k = 0; k < a.size() && k < b.size(); ++k)
    if ((a[k] > 0.0) != (b[k] > 0.0)) return true;
  return false;
}

// Walks the Delaunay edges whose ends disagree and that span more than one lattice step.
template <class Visit>
void forEachCoarseBoundaryEdge(const std::map<LatticeIndex, Margins>& samples, Visit visit) {
  std::vector<LatticeIndex> index;
  std::vector<Point2> points;
  std::vector<const Margins*> margins;
  for (const auto& [p, m] : samples) {
    index.push_back(p);
    points.push_back({double(p.i), double(p.j)});
    margins.push_back(&m);
  }
  if (points.size() < 3) return;
  const DelaunayMesh mesh(points);
  for (const auto& [a, b] : mesh.edges()) {
    const LatticeIndex pa = index[a], pb = index[b];
    if (std::max(std::abs(pa.i - pb.i), std::abs(pa.j - pb.j)) <= 1) continue;
    if (!disagree(*margins[a], *margins[b])) continue;
    // Nearest lattice point to the middle; strictly between the ends along the longer extent.
    const LatticeIndex mid{static_cast<int>(std::lround(0.5 * (pa.i + pb.i))),
                           static_cast<int>(std::lround(0.5 * (pa.j + pb.j)))};
    visit(mid);
  }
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

std::vector<LatticeIndex> refinementPoints(const std::map<LatticeIndex, Margins>& samples) {
  std::set<LatticeIndex> out;
  forEachCoarseBoundaryEdge(samples, [&](LatticeIndex mid) {
    if (!samples.count(mid)) out.insert(mid);
  });
  return {out.begin(), out.end()};
}

int unresolvedEdges(const std::map<LatticeIndex, Margins>& samples) {
  int count = 0;
  forEachCoarseBoundaryEdge(samples, [&](LatticeIndex mid) { count += samples.count(mid) ? 1 : 0; });
  return count;
}

SamplerResult sampleAdaptively(const SamplerOptions& options, const PointEvaluator& evaluate,
                               const std::map<LatticeIndex, Margins>& known,
                               const std::function<void(const SamplerProgress&)>& progress) {
  SamplerResult result;
  std::mutex lock;
  SamplerProgress state;
  auto cancelled = [&] { return options.cancel && options.cancel->load(); };

  std::vector<LatticeIndex> round = coarseLattice(options.resolution, options.coarse);
  while (!round.empty()) {
    // Known points cost nothing; the rest run on the pool.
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
    std::atomic<size_t> next{0};
    auto worker = [&] {
      for (size_t k = next++; k < todo.size(); k = next++) {
        if (cancelled()) return;
        std::optional<Margins> m = evaluate(todo[k]);
        if (!m) return;  // cancelled mid-point: nothing to keep
        std::lock_guard<std::mutex> guard(lock);
        result.samples[todo[k]] = std::move(*m);
        ++result.evaluated;
        ++state.finished, ++state.round_finished;
        if (progress) progress(state);
      }
    };
    const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(todo.size())));
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (auto& t : pool) t.join();
    if (cancelled()) {
      result.interrupted = true;
      break;
    }
    round = refinementPoints(result.samples);
    if (!round.empty()) ++result.rounds, ++state.round;
  }
  return result;
}

}  // namespace ejtune
