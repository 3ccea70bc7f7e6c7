// The plane geometry of region reports (SPEC §6), behind a plain interface so that CGAL stays in
// one translation unit (region_geometry.cpp): a Delaunay triangulation of the sample points
// (CGAL::Delaunay_triangulation_2, exact predicates), regions as polygons with holes built from
// the classified samples, their areas and the areas of their intersections (CGAL's Boolean set
// operations on an exact-constructions kernel, so that shared edges of neighbouring pieces meet
// exactly and no sliver is lost or counted twice).
#pragma once

#include <array>
#include <memory>
#include <vector>

namespace ejtune {

struct Point2 {
  double x = 0.0, y = 0.0;
};

/// A closed ring of vertices (the last one joins the first; not repeated).
using Ring = std::vector<Point2>;

struct PolygonWithHoles {
  Ring outer;               ///< counter-clockwise
  std::vector<Ring> holes;  ///< clockwise
};

/// A region of the plane as a set of disjoint polygons with holes.
struct PlaneRegion {
  std::vector<PolygonWithHoles> polygons;
  double area = 0.0;
};

/// Delaunay triangulation of a point set; vertices are named by their index in that set.
/// Duplicate points are merged (the first index wins).
class DelaunayMesh {
 public:
  explicit DelaunayMesh(const std::vector<Point2>& points);
  ~DelaunayMesh();
  DelaunayMesh(DelaunayMesh&&) noexcept;
  DelaunayMesh& operator=(DelaunayMesh&&) noexcept;

  /// Every finite edge once, as (i, j) with i < j.
  std::vector<std::array<int, 2>> edges() const;
  /// Every finite triangle, counter-clockwise.
  std::vector<std::array<int, 3>> triangles() const;
  /// The index of the point nearest to p (−1 when the mesh is empty).
  int nearest(Point2 p) const;
  /// The triangle containing p and p's barycentric weights in it; false outside the convex hull.
  bool locate(Point2 p, std::array<int, 3>& vertices, std::array<double, 3>& weights) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The set where the piecewise-linear interpolant of f over the triangles is positive:
/// each triangle is cut along the zero line of its linear interpolant (marching triangles), and
/// the pieces are joined into polygons. f has one value per point. The crossing on an edge is
/// computed from the edge's two end values in a fixed order, so neighbouring pieces share it.
PlaneRegion positiveRegion(const std::vector<Point2>& points,
                           const std::vector<std::array<int, 3>>& triangles,
                           const std::vector<double>& f);

/// Area of a ∩ b.
double intersectionArea(const PlaneRegion& a, const PlaneRegion& b);

/// Signed area of a ring (positive when counter-clockwise), by the shoelace formula.
double ringArea(const Ring& ring);

}  // namespace ejtune
