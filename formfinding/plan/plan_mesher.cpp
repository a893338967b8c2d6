#include "formfinding/plan/plan_mesher.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <list>
#include <unordered_map>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/plan/polygon_predicates.h"

namespace ff {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Delaunay_mesh_vertex_base_2<K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds>;
using Criteria = CGAL::Delaunay_mesh_size_criteria_2<CDT>;
using Mesher = CGAL::Delaunay_mesher_2<CDT, Criteria>;
using Point = CDT::Point;

// Roughly how many vertices a size bound m gives: a / m^2 + p / m. Refined meshes have interior
// edges of about 0.7 m on average (lattice-seeded ones the lattice spacing), each vertex owning
// two near-equilateral triangles; the outline adds about perimeter / m vertices of its own (a long
// thin outline has few interior vertices, and this also bounds the lattice's grid of buckets).
struct VertexEstimate {
  double a = 0, p = 0;  // the area and perimeter coefficients
  double at(double m) const { return a / (m * m) + p / m; }
  double smallestBound(double limit) const { return (p + std::sqrt(p * p + 4 * limit * a)) / (2 * limit); }
};

VertexEstimate estimateVertices(const Outline& outline, double area, const PlanMeshOptions& o) {
  const double k = o.lattice_seed ? o.lattice_spacing : 0.7;
  VertexEstimate e;
  e.a = area / (std::sqrt(3.0) / 2.0 * k * k);
  auto addPolygon = [&](const Polygon2& poly) {
    for (size_t i = 0; i < poly.size(); ++i) e.p += (poly[(i + 1) % poly.size()] - poly[i]).norm();
  };
  addPolygon(outline.outer);
  for (const auto& h : outline.holes) addPolygon(h);
  return e;
}


// Seed points for the refinement: a triangular lattice of spacing s over the domain, kept at least
// 0.6 s away from every outline segment (the mesher grades the band along the boundary). Its
// interior triangles are equilateral, already meet both criteria, and never enter CGAL's queue
// of bad faces, which dominates the cost of refining from the outline alone (~5x faster at 1e6).
std::vector<Point> latticePoints(const Outline& outline, double s) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segs;
  auto addPolygon = [&](const Polygon2& p) {
    for (size_t i = 0; i < p.size(); ++i) segs.emplace_back(p[i], p[(i + 1) % p.size()]);
  };
  addPolygon(outline.outer);
  for (const auto& h : outline.holes) addPolygon(h);
  for (const auto& p : outline.points) segs.emplace_back(p, p);  // keep the lattice off them too
  double xmin = outline.outer[0].x(), xmax = xmin, ymin = outline.outer[0].y(), ymax = ymin;
  for (const auto& p : outline.outer) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  // Segments bucketed in a grid of cell size s (sampled every s/2 along each segment).
  const double cell = s;
  const long nx = static_cast<long>((xmax - xmin) / cell) + 3, ny = static_cast<long>((ymax - ymin) / cell) + 3;
  auto cellOf = [&](double x, double y) {
    const long i = std::min(nx - 1, std::max(0L, static_cast<long>((x - xmin) / cell) + 1));
    const long j = std::min(ny - 1, std::max(0L, static_cast<long>((y - ymin) / cell) + 1));
    return j * nx + i;
  };
  std::unordered_map<long, std::vector<int>> buckets;
  for (size_t k = 0; k < segs.size(); ++k) {
    const Eigen::Vector2d a = segs[k].first, b = segs[k].second;
    const int steps = static_cast<int>(std::ceil((b - a).norm() / (0.5 * cell))) + 1;
    long last = -1;
    for (int t = 0; t <= steps; ++t) {
      const Eigen::Vector2d p = a + (b - a) * (double(t) / steps);
      const long c = cellOf(p.x(), p.y());
      if (c != last) buckets[c].push_back(static_cast<int>(k));
      last = c;
    }
  }
  const double keep = 0.6 * s, keep2 = keep * keep;
  auto farFromBoundary = [&](const Eigen::Vector2d& p) {
    const long c = cellOf(p.x(), p.y());
    for (long dj = -1; dj <= 1; ++dj)
      for (long di = -1; di <= 1; ++di) {
        auto it = buckets.find(c + dj * nx + di);
        if (it == buckets.end()) continue;
        for (int k : it->second) {
          const Eigen::Vector2d a = segs[k].first, d = segs[k].second - a;
          const double dd = d.squaredNorm();
          const double t = dd > 0 ? std::min(1.0, std::max(0.0, (p - a).dot(d) / dd)) : 0.0;
          if ((a + t * d - p).squaredNorm() < keep2) return false;
        }
      }
    return true;
  };
  // Rows of the lattice; each row's inside intervals from its crossings with the segments, found
  // with a sweep over segments sorted by their lower y.
  std::vector<int> order(segs.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  auto lowY = [&](int k) { return std::min(segs[k].first.y(), segs[k].second.y()); };
  auto highY = [&](int k) { return std::max(segs[k].first.y(), segs[k].second.y()); };
  std::sort(order.begin(), order.end(), [&](int l, int r) { return lowY(l) < lowY(r); });
  std::vector<Point> points;
  std::vector<int> active;
  std::vector<double> xs;
  size_t next = 0;
  const double h = s * std::sqrt(3.0) / 2;
  for (long row = 0;; ++row) {
    const double y = ymin + (row + 0.5) * h;
    if (y >= ymax) break;
    while (next < order.size() && lowY(order[next]) <= y) active.push_back(order[next++]);
    active.erase(std::remove_if(active.begin(), active.end(), [&](int k) { return highY(k) < y; }), active.end());
    xs.clear();
    for (int k : active) {
      const Eigen::Vector2d a = segs[k].first, b = segs[k].second;
      if ((a.y() > y) == (b.y() > y)) continue;  // half-open rule: each crossing counted once
      xs.push_back(a.x() + (y - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
    }
    std::sort(xs.begin(), xs.end());
    const double offset = (row % 2) ? 0.5 * s : 0.0;
    for (size_t m = 0; m + 1 < xs.size(); m += 2) {
      for (double x = xmin + offset + std::ceil((xs[m] - xmin - offset) / s) * s; x < xs[m + 1]; x += s) {
        const Eigen::Vector2d p(x, y);
        if (farFromBoundary(p)) points.emplace_back(x, y);
      }
    }
  }
  return points;
}

}  // namespace

void PlanMeshOptions::validate() const {
  if (!std::isfinite(max_edge) || max_edge <= 0)
    throw Error("max_edge = " + formatNumber(max_edge, 4) + " must be a positive length (plan units)");
  if (!(min_angle_deg > 0) || min_angle_deg > 30)
    throw Error("minimum angle " + formatNumber(min_angle_deg, 4) + " degrees is out of range: use a bound in (0, 30]");
  if (max_vertices < 3) throw Error("max_vertices must be at least 3");
  if (lattice_seed && !(lattice_spacing > 0.3 && lattice_spacing < 1))
    throw Error("lattice_spacing " + formatNumber(lattice_spacing, 4) + " must be in (0.3, 1) (a fraction of max_edge)");
}

PlanMeshResult meshPlan(const Outline& outline, const PlanMeshOptions& options) {
  options.validate();
  validateOutline(outline);
  const double area = outlineArea(outline);
  const VertexEstimate vertices = estimateVertices(outline, area, options);
  const double estimate = vertices.at(options.max_edge);
  if (estimate > static_cast<double>(options.max_vertices)) {
    const double smallest = vertices.smallestBound(static_cast<double>(options.max_vertices));
    throw Error("max_edge " + formatNumber(options.max_edge, 4) + " would give about " + formatNumber(estimate, 4) + " vertices (limit " +
                std::to_string(options.max_vertices) + "); use max_edge >= " + formatNumber(smallest, 4));
  }

  CDT cdt;
  std::vector<CDT::Vertex_handle> outline_vertices;
  auto insertPolygon = [&](const Polygon2& poly) {
    std::vector<CDT::Vertex_handle> handles;
    handles.reserve(poly.size());
    for (const auto& p : poly) handles.push_back(cdt.insert(Point(p.x(), p.y())));
    for (size_t i = 0; i < handles.size(); ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % handles.size()]);
    outline_vertices.insert(outline_vertices.end(), handles.begin(), handles.end());
  };
  insertPolygon(outline.outer);
  for (const auto& h : outline.holes) insertPolygon(h);
  for (const auto& p : outline.points) outline_vertices.push_back(cdt.insert(Point(p.x(), p.y())));

  // A seed strictly inside each hole: the centroid of a constrained triangle lying in it (every
  // face of the CDT is inside or outside each polygon, since polygon edges are constraints).
  std::list<Point> seeds;
  for (const auto& hole : outline.holes) {
    bool found = false;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end() && !found; ++f) {
      const Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      if (sideOfPolygon(hole, Eigen::Vector2d(c.x(), c.y())) == PolygonSide::Inside) {
        seeds.push_back(c);
        found = true;
      }
    }
    if (!found) throw Error("outline: could not find the inside of a hole; check that holes have positive area");
  }

  if (options.lattice_seed) {
    const std::vector<Point> lattice = latticePoints(outline, options.lattice_spacing * options.max_edge);
    cdt.insert(lattice.begin(), lattice.end());
  }

  const double s = std::sin(options.min_angle_deg * M_PI / 180.0);
  Mesher mesher(cdt);
  mesher.set_criteria(Criteria(s * s, options.max_edge));
  mesher.set_seeds(seeds.begin(), seeds.end(), false);
  mesher.refine_mesh();

  // Vertex ids: outline points first (in outline order), then Steiner points in CGAL's order.
  std::unordered_map<CDT::Vertex_handle, int> id;
  id.reserve(cdt.number_of_vertices());
  std::vector<Point> points;
  auto idOf = [&](CDT::Vertex_handle v) {
    auto it = id.find(v);
    if (it != id.end()) return it->second;
    const int k = static_cast<int>(points.size());
    id.emplace(v, k);
    points.push_back(v->point());
    return k;
  };
  for (auto v : outline_vertices) idOf(v);
  std::vector<std::array<int, 3>> faces;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (!f->is_in_domain()) continue;
    faces.push_back({idOf(f->vertex(0)), idOf(f->vertex(1)), idOf(f->vertex(2))});
  }
  if (faces.empty()) throw Error("outline: the mesher produced no triangles inside the outline");

  Eigen::MatrixX3d V(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(i) << points[i].x(), points[i].y(), 0.0;
  Eigen::MatrixX3i F(faces.size(), 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    F.row(f) << faces[f][0], faces[f][1], faces[f][2];
    // CGAL's finite faces are counter-clockwise; guard anyway.
    if (faceNormal(V, F, static_cast<Eigen::Index>(f)).z() < 0) std::swap(F(f, 1), F(f, 2));
  }
  PlanMeshResult result;
  result.mesh = buildMesh(V, F);
  result.min_angle_deg = minAngleDegrees(result.mesh);
  result.max_edge_length = maxEdgeLength(result.mesh);
  result.area = meshArea(result.mesh);
  return result;
}

double minAngleDegrees(const TriMesh& mesh) { return minimumAngleDegrees(vertexMatrix(mesh), faceMatrix(mesh)); }

double maxEdgeLength(const TriMesh& mesh) {
  double longest = 0;
  for (const auto& e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    longest = std::max(longest, (mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h))).norm());
  }
  return longest;
}

}  // namespace ff
