// The only translation unit that includes CGAL (it compiles slowly): keep it that way.
//
// Triangulation: exact predicates, inexact constructions (EPICK) suffice, since a Delaunay
// triangulation only decides orientations and in-circle tests on the input points.
// Polygons: the Boolean set operations construct intersection points, so they run on the exact
// kernel (EPECK). Every vertex we hand them is a double (a sample or an edge crossing computed in
// double once), so converting back to double at the end loses nothing for the pieces' vertices.
#include "reports/region_geometry.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <map>
#include <utility>

namespace ejtune {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Epick>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Epick, Tds>;

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using ExactPolygon = CGAL::Polygon_2<Epeck>;
using ExactPolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;
using ExactPolygonSet = CGAL::Polygon_set_2<Epeck>;

Ring toRing(const ExactPolygon& polygon) {
  Ring ring;
  ring.reserve(polygon.size());
  for (auto v = polygon.vertices_begin(); v != polygon.vertices_end(); ++v)
    ring.push_back({CGAL::to_double(v->x()), CGAL::to_double(v->y())});
  return ring;
}

ExactPolygon toExact(const Ring& ring) {
  ExactPolygon polygon;
  for (const Point2& p : ring) polygon.push_back(Epeck::Point_2(p.x, p.y));
  return polygon;
}

// Area of a polygon set, summed exactly and rounded once.
PlaneRegion toRegion(const ExactPolygonSet& set) {
  std::vector<ExactPolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  PlaneRegion region;
  Epeck::FT area = 0;
  for (const auto& part : parts) {
    PolygonWithHoles out;
    out.outer = toRing(part.outer_boundary());
    area += part.outer_boundary().area();
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      out.holes.push_back(toRing(*h));
      area -= CGAL::abs(h->area());
    }
    region.polygons.push_back(std::move(out));
  }
  region.area = CGAL::to_double(area);
  return region;
}

ExactPolygonSet toExactSet(const PlaneRegion& region) {
  ExactPolygonSet set;
  for (const auto& part : region.polygons) {
    ExactPolygon outer = toExact(part.outer);
    if (outer.is_clockwise_oriented()) outer.reverse_orientation();
    std::vector<ExactPolygon> holes;
    for (const Ring& h : part.holes) {
      ExactPolygon hole = toExact(h);
      if (hole.is_counterclockwise_oriented()) hole.reverse_orientation();
      holes.push_back(std::move(hole));
    }
    set.join(ExactPolygonWithHoles(outer, holes.begin(), holes.end()));
  }
  return set;
}

}  // namespace

struct DelaunayMesh::Impl {
  Delaunay dt;
  std::vector<Point2> points;
};

DelaunayMesh::DelaunayMesh(const std::vector<Point2>& points) : impl_(std::make_unique<Impl>()) {
  impl_->points = points;
  // Merge duplicates ourselves so that the first index names the vertex.
  std::map<std::pair<double, double>, int> first;
  std::vector<std::pair<Epick::Point_2, int>> unique;
  for (int i = 0; i < static_cast<int>(points.size()); ++i)
    if (first.emplace(std::make_pair(points[i].x, points[i].y), i).second)
      unique.emplace_back(Epick::Point_2(points[i].x, points[i].y), i);
  impl_->dt.insert(unique.begin(), unique.end());
}

DelaunayMesh::~DelaunayMesh() = default;
DelaunayMesh::DelaunayMesh(DelaunayMesh&&) noexcept = default;
DelaunayMesh& DelaunayMesh::operator=(DelaunayMesh&&) noexcept = default;

std::vector<std::array<int, 2>> DelaunayMesh::edges() const {
  std::vector<std::array<int, 2>> out;
  for (auto e = impl_->dt.finite_edges_begin(); e != impl_->dt.finite_edges_end(); ++e) {
    const int a = e->first->vertex(Delaunay::cw(e->second))->info();
    const int b = e->first->vertex(Delaunay::ccw(e->second))->info();
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  return out;
}

std::vector<std::array<int, 3>> DelaunayMesh::triangles() const {
  std::vector<std::array<int, 3>> out;
  for (auto f = impl_->dt.finite_faces_begin(); f != impl_->dt.finite_faces_end(); ++f)
    out.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  return out;
}

int DelaunayMesh::nearest(Point2 p) const {
  if (impl_->dt.number_of_vertices() == 0) return -1;
  return impl_->dt.nearest_vertex(Epick::Point_2(p.x, p.y))->info();
}

bool DelaunayMesh::locate(Point2 p, std::array<int, 3>& vertices, std::array<double, 3>& weights) const {
  if (impl_->dt.dimension() < 2) return false;
  Delaunay::Locate_type type;
  int li = 0;
  const auto face = impl_->dt.locate(Epick::Point_2(p.x, p.y), type, li);
  if (type == Delaunay::OUTSIDE_CONVEX_HULL || type == Delaunay::OUTSIDE_AFFINE_HULL ||
      impl_->dt.is_infinite(face))
    return false;
  const auto& pts = impl_->points;
  for (int k = 0; k < 3; ++k) vertices[k] = face->vertex(k)->info();
  const Point2 a = pts[vertices[0]], b = pts[vertices[1]], c = pts[vertices[2]];
  const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  weights[1] = ((p.x - a.x) * (c.y - a.y) - (c.x - a.x) * (p.y - a.y)) / det;
  weights[2] = ((b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y)) / det;
  weights[0] = 1.0 - weights[1] - weights[2];
  return true;
}

PlaneRegion positiveRegion(const std::vector<Point2>& points,
                           const std::vector<std::array<int, 3>>& triangles,
                           const std::vector<double>& f) {
  // Where the zero line of the linear interpolant crosses edge (i, j), f(i) and f(j) of opposite
  // signs: always computed from the lower index, so both triangles of the edge get the same point.
  auto crossing = [&](int i, int j) {
    if (i > j) std::swap(i, j);
    const double t = f[i] / (f[i] - f[j]);
    return Point2{points[i].x + t * (points[j].x - points[i].x), points[i].y + t * (points[j].y - points[i].y)};
  };
  std::vector<ExactPolygon> pieces;
  for (const auto& tri : triangles) {
    Ring piece;
    for (int k = 0; k < 3; ++k) {
      const int i = tri[k], j = tri[(k + 1) % 3];
      const bool in_i = f[i] > 0.0, in_j = f[j] > 0.0;
      if (in_i) piece.push_back(points[i]);
      if (in_i != in_j) piece.push_back(crossing(i, j));
    }
    // A vertex with f = 0 exactly gives the same crossing twice: drop the repeat.
    Ring clean;
    for (const Point2& p : piece)
      if (clean.empty() || p.x != clean.back().x || p.y != clean.back().y) clean.push_back(p);
    while (clean.size() > 1 && clean.front().x == clean.back().x && clean.front().y == clean.back().y)
      clean.pop_back();
    if (clean.size() < 3) continue;
    ExactPolygon polygon = toExact(clean);
    if (polygon.orientation() == CGAL::COLLINEAR) continue;
    if (polygon.is_clockwise_oriented()) polygon.reverse_orientation();
    pieces.push_back(std::move(polygon));
  }
  ExactPolygonSet set;
  set.join(pieces.begin(), pieces.end());
  return toRegion(set);
}

double intersectionArea(const PlaneRegion& a, const PlaneRegion& b) {
  if (a.polygons.empty() || b.polygons.empty()) return 0.0;
  ExactPolygonSet set = toExactSet(a);
  set.intersection(toExactSet(b));
  return toRegion(set).area;
}

double ringArea(const Ring& ring) {
  double twice = 0.0;
  for (size_t k = 0; k < ring.size(); ++k) {
    const Point2& p = ring[k];
    const Point2& q = ring[(k + 1) % ring.size()];
    twice += p.x * q.y - q.x * p.y;
  }
  return 0.5 * twice;
}

}  // namespace ejtune
