// The adaptive sampler on verdicts whose boundaries are known exactly: it must resolve them as
// finely as the full grid for a fraction of its evaluations, and resume without redoing points.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <numbers>

#include "reports/region_geometry.hpp"
#include "reports/region_sampler.hpp"

namespace ejtune {
namespace {

constexpr int R = 40;

// Two verdicts on the lattice [0, 39]²: a disk of radius 11 around (17.3, 21.6) and a half-plane.
Margins verdicts(LatticeIndex p) {
  return {11.0 - std::hypot(p.i - 17.3, p.j - 21.6), (p.i + 0.5 * p.j) - 30.2};
}

double area(const std::map<LatticeIndex, Margins>& samples, size_t which) {
  std::vector<Point2> points;
  std::vector<double> f;
  for (const auto& [p, m] : samples) points.push_back({double(p.i), double(p.j)}), f.push_back(m[which]);
  return positiveRegion(points, DelaunayMesh(points).triangles(), f).area;
}

TEST(RegionSampler, CoarseLatticeSpansTheGrid) {
  const auto c = coarseLattice(40, 9);
  EXPECT_EQ(c.size(), 81u);
  EXPECT_EQ(c.front().i, 0);
  EXPECT_EQ(c.back().i, 39);
  EXPECT_EQ(c.back().j, 39);
  EXPECT_EQ(coarseLattice(5, 9).size(), 25u);  // never more than the grid
}

TEST(RegionSampler, ResolvesBoundariesToTheGridForAFractionOfIt) {
  SamplerOptions options;
  options.resolution = R;
  options.threads = 2;
  const SamplerResult r = sampleAdaptively(options, [](LatticeIndex p) { return std::optional<Margins>(verdicts(p)); });
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.evaluated, static_cast<int>(r.samples.size()));
  // Done means: no boundary edge longer than a lattice step is left that a new point could split.
  EXPECT_TRUE(refinementPoints(r.samples).empty());
  // Boundary length ≈ 2π·11 + the chord of the half-plane (≈ 40): a band of points around it,
  // well under the full grid.
  EXPECT_LT(r.evaluated, 0.4 * R * R);
  // The areas match the exact shapes to what the grid resolves: the disk (all inside the
  // square) and the half-plane i + j/2 > 30.2 cut by the square (a trapezoid: exact, since the
  // margin is linear and no edge with disagreeing ends is longer than a grid step).
  EXPECT_NEAR(area(r.samples, 0), std::numbers::pi * 121.0, 0.01 * std::numbers::pi * 121.0);
  // ∫_0^39 (39 − max(0, 30.2 − j/2)) dj with the line i = 30.2 − j/2 inside for every j ∈ [0, 39].
  const double trapezoid = 39.0 * 39.0 - (30.2 * 39.0 - 0.25 * 39.0 * 39.0);
  EXPECT_NEAR(area(r.samples, 1), trapezoid, 1e-6 * trapezoid);
}

// Issue 25: the points of a stage are bounded; the refinement stops before a round that would
// pass the budget, and says so.
TEST(RegionSampler, StopsRefiningAtThePointBudget) {
  SamplerOptions options;
  options.resolution = R;
  options.threads = 2;
  const SamplerResult free = sampleAdaptively(options, [](LatticeIndex p) { return std::optional<Margins>(verdicts(p)); });
  EXPECT_FALSE(free.budget_reached);
  options.max_points = free.samples.size() / 2;
  const SamplerResult bounded =
      sampleAdaptively(options, [](LatticeIndex p) { return std::optional<Margins>(verdicts(p)); });
  EXPECT_TRUE(bounded.budget_reached);
  EXPECT_LE(bounded.samples.size(), options.max_points);
  EXPECT_GE(bounded.samples.size(), 81u);  // the coarse 9 × 9 round at least
  EXPECT_FALSE(bounded.interrupted);
}

TEST(RegionSampler, ResumesWithoutRedoingFinishedPoints) {
  SamplerOptions options;
  options.resolution = R;
  options.threads = 1;
  const SamplerResult full = sampleAdaptively(options, [](LatticeIndex p) { return std::optional<Margins>(verdicts(p)); });

  std::atomic<bool> cancel{false};
  std::atomic<int> count{0};
  options.cancel = &cancel;
  const SamplerResult first = sampleAdaptively(options, [&](LatticeIndex p) -> std::optional<Margins> {
    if (++count > 150) {  // Ctrl-C after 150 points
      cancel = true;
      return std::nullopt;
    }
    return verdicts(p);
  });
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.evaluated, 150);

  cancel = false;
  std::atomic<int> again{0};
  const SamplerResult second = sampleAdaptively(
      options,
      [&](LatticeIndex p) {
        ++again;
        EXPECT_FALSE(first.samples.count(p)) << "redid a finished point";
        return std::optional<Margins>(verdicts(p));
      },
      first.samples);
  EXPECT_FALSE(second.interrupted);
  EXPECT_EQ(second.reused, 150);
  EXPECT_EQ(first.evaluated + second.evaluated, full.evaluated);
  EXPECT_EQ(second.samples.size(), full.samples.size());
  for (const auto& [p, m] : full.samples) EXPECT_TRUE(second.samples.count(p));
}

}  // namespace
}  // namespace ejtune
