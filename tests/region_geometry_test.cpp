// The CGAL geometry of region reports against shapes whose areas are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reports/region_geometry.hpp"

namespace ejtune {
namespace {

struct Grid {
  std::vector<Point2> points;
  std::vector<std::array<int, 3>> triangles;
};

// An n × n grid on the unit square, Delaunay-triangulated by CGAL.
Grid unitGrid(int n) {
  Grid g;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g.points.push_back({double(i) / (n - 1), double(j) / (n - 1)});
  g.triangles = DelaunayMesh(g.points).triangles();
  return g;
}

template <class F>
std::vector<double> sample(const Grid& g, F f) {
  std::vector<double> v;
  for (const auto& p : g.points) v.push_back(f(p.x, p.y));
  return v;
}

TEST(RegionGeometry, TriangulationCoversTheSquare) {
  const Grid g = unitGrid(6);
  double area = 0.0;
  for (const auto& t : g.triangles) area += ringArea({g.points[t[0]], g.points[t[1]], g.points[t[2]]});
  EXPECT_NEAR(area, 1.0, 1e-12);  // counter-clockwise triangles tiling the unit square
  // Euler: a triangulation of V points with h on the hull has 2V − 2 − h triangles and 3V − 3 − h edges;
  // on a grid the collinear hull points count, h = 4(n − 1).
  const int V = 36, h = 20;
  EXPECT_EQ(static_cast<int>(g.triangles.size()), 2 * V - 2 - h);
  EXPECT_EQ(static_cast<int>(DelaunayMesh(g.points).edges().size()), 3 * V - 3 - h);
}

TEST(RegionGeometry, LocateGivesBarycentricWeightsThatReproduceLinearFunctions) {
  const Grid g = unitGrid(5);
  const DelaunayMesh mesh(g.points);
  std::array<int, 3> v;
  std::array<double, 3> w;
  ASSERT_TRUE(mesh.locate({0.33, 0.71}, v, w));
  double x = 0, y = 0;
  for (int k = 0; k < 3; ++k) x += w[k] * g.points[v[k]].x, y += w[k] * g.points[v[k]].y;
  EXPECT_NEAR(x, 0.33, 1e-12);
  EXPECT_NEAR(y, 0.71, 1e-12);
  EXPECT_FALSE(mesh.locate({1.5, 0.5}, v, w));
  EXPECT_EQ(g.points[mesh.nearest({0.26, 0.74})].x, 0.25);
  EXPECT_EQ(g.points[mesh.nearest({0.26, 0.74})].y, 0.75);
}

TEST(RegionGeometry, HalfPlaneOfALinearFieldIsExact) {
  // The interpolant of a linear f is f itself: {x > 0.37} ∩ square has area 0.63, to rounding.
  const Grid g = unitGrid(11);
  const PlaneRegion r = positiveRegion(g.points, g.triangles, sample(g, [](double x, double) { return x - 0.37; }));
  EXPECT_NEAR(r.area, 0.63, 1e-12);
  ASSERT_EQ(r.polygons.size(), 1u);
  EXPECT_TRUE(r.polygons[0].holes.empty());
  EXPECT_NEAR(ringArea(r.polygons[0].outer), 0.63, 1e-12);
}

TEST(RegionGeometry, IntersectionOfTwoHalfPlanes) {
  const Grid g = unitGrid(11);
  const PlaneRegion a = positiveRegion(g.points, g.triangles, sample(g, [](double x, double) { return x - 0.37; }));
  const PlaneRegion b = positiveRegion(g.points, g.triangles, sample(g, [](double, double y) { return 0.52 - y; }));
  EXPECT_NEAR(b.area, 0.52, 1e-12);
  EXPECT_NEAR(intersectionArea(a, b), 0.63 * 0.52, 1e-12);
  EXPECT_NEAR(intersectionArea(a, a), a.area, 1e-12);
}

TEST(RegionGeometry, DiskAndAnnulusAreas) {
  const Grid g = unitGrid(101);
  const double r0 = 0.3, r1 = 0.15, r2 = 0.4;
  auto radius = [](double x, double y) { return std::hypot(x - 0.5, y - 0.5); };
  const PlaneRegion disk = positiveRegion(g.points, g.triangles, sample(g, [&](double x, double y) { return r0 - radius(x, y); }));
  EXPECT_NEAR(disk.area, std::numbers::pi * r0 * r0, 2e-4);
  const PlaneRegion annulus = positiveRegion(
      g.points, g.triangles, sample(g, [&](double x, double y) { return (radius(x, y) - r1) * (r2 - radius(x, y)); }));
  EXPECT_NEAR(annulus.area, std::numbers::pi * (r2 * r2 - r1 * r1), 5e-4);
  ASSERT_EQ(annulus.polygons.size(), 1u);
  EXPECT_EQ(annulus.polygons[0].holes.size(), 1u);
  // Disk ∩ annulus = the ring between r1 and r0.
  EXPECT_NEAR(intersectionArea(disk, annulus), std::numbers::pi * (r0 * r0 - r1 * r1), 5e-4);
}

TEST(RegionGeometry, EmptyAndFullRegions) {
  const Grid g = unitGrid(4);
  EXPECT_EQ(positiveRegion(g.points, g.triangles, sample(g, [](double, double) { return -1.0; })).area, 0.0);
  EXPECT_NEAR(positiveRegion(g.points, g.triangles, sample(g, [](double, double) { return 1.0; })).area, 1.0, 1e-12);
  // A zero exactly at the grid points is outside (f > 0 is inside).
  const PlaneRegion r = positiveRegion(g.points, g.triangles, sample(g, [](double x, double) { return x - 1.0 / 3; }));
  EXPECT_NEAR(r.area, 2.0 / 3, 1e-12);
}

}  // namespace
}  // namespace ejtune
