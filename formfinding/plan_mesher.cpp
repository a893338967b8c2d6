#include "formfinding/plan_mesher.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Delaunay_mesh_size_criteria_2.h>
#include <CGAL/Delaunay_mesh_vertex_base_2.h>
#include <CGAL/Delaunay_mesher_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <list>
#include <unordered_map>

#include "formfinding/error.h"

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

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

bool inside(const Polygon2& poly, double x, double y) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a.y() > y) != (b.y() > y) && x < (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
  }
  return in;
}

// Roughly how many vertices a size bound gives: refined meshes have edges of about 0.7 max_edge
// on average, each vertex owning two near-equilateral triangles.
double estimateVertices(double area, double max_edge) {
  const double l = 0.7 * max_edge;
  return area / (std::sqrt(3.0) / 2.0 * l * l);
}

}  // namespace

void PlanMeshOptions::validate() const {
  if (!std::isfinite(max_edge) || max_edge <= 0)
    throw Error("max_edge = " + fmt(max_edge) + " must be a positive length (plan units)");
  if (!(min_angle_deg > 0) || min_angle_deg > 30)
    throw Error("minimum angle " + fmt(min_angle_deg) + " degrees is out of range: use a bound in (0, 30]");
  if (max_vertices < 3) throw Error("max_vertices must be at least 3");
}

PlanMeshResult meshPlan(const Outline& outline, const PlanMeshOptions& options) {
  options.validate();
  validateOutline(outline);
  const double area = outlineArea(outline);
  const double estimate = estimateVertices(area, options.max_edge);
  if (estimate > static_cast<double>(options.max_vertices)) {
    const double smallest = options.max_edge * std::sqrt(estimate / options.max_vertices);
    throw Error("max_edge " + fmt(options.max_edge) + " would give about " + fmt(estimate) + " vertices (limit " +
                std::to_string(options.max_vertices) + "); use max_edge >= " + fmt(smallest));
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

  // A seed strictly inside each hole: the centroid of a constrained triangle lying in it (every
  // face of the CDT is inside or outside each polygon, since polygon edges are constraints).
  std::list<Point> seeds;
  for (const auto& hole : outline.holes) {
    bool found = false;
    for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end() && !found; ++f) {
      const Point c = CGAL::centroid(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      if (inside(hole, c.x(), c.y())) {
        seeds.push_back(c);
        found = true;
      }
    }
    if (!found) throw Error("outline: could not find the inside of a hole; check that holes have positive area");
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
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    if ((b - a).cross(c - a).z() < 0) std::swap(F(f, 1), F(f, 2));
  }
  PlanMeshResult result;
  result.mesh = buildMesh(V, F);
  result.min_angle_deg = minAngleDegrees(result.mesh);
  result.max_edge_length = maxEdgeLength(result.mesh);
  result.area = meshArea(result.mesh);
  return result;
}

double minAngleDegrees(const TriMesh& mesh) {
  double smallest = 180;
  for (const auto& f : mesh.faces()) {
    Eigen::Vector3d p[3];
    int k = 0;
    for (const auto& v : mesh.fv_range(f)) p[k++] = toEigen(mesh.point(v));
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = p[(c + 1) % 3] - p[c], w = p[(c + 2) % 3] - p[c];
      const double angle = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / M_PI;
      smallest = std::min(smallest, angle);
    }
  }
  return smallest;
}

double maxEdgeLength(const TriMesh& mesh) {
  double longest = 0;
  for (const auto& e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    longest = std::max(longest, (mesh.point(mesh.to_vertex_handle(h)) - mesh.point(mesh.from_vertex_handle(h))).norm());
  }
  return longest;
}

}  // namespace ff
