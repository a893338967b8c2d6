#include "formfinding/shell/supports.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/mesh/boundary_loops.h"

namespace ff {

std::vector<bool> boundaryVertices(const TriMesh& plan) {
  std::vector<bool> boundary(plan.n_vertices(), false);
  for (const auto& v : plan.vertices()) boundary[v.idx()] = plan.is_boundary(v);
  return boundary;
}

namespace {

Eigen::Vector2d xy(const TriMesh& plan, int v) {
  const auto& p = plan.point(TriMesh::VertexHandle(v));
  return {p[0], p[1]};
}

}  // namespace

std::vector<bool> outerBoundaryVertices(const TriMesh& plan) {
  std::vector<bool> outer(plan.n_vertices(), false);
  const std::vector<std::vector<int>> loops = boundaryLoops(plan);
  double largest = -1;
  const std::vector<int>* best = nullptr;
  for (const auto& loop : loops) {
    const double a = loopDoubleArea(plan, loop);
    if (std::abs(a) > largest) {
      largest = std::abs(a);
      best = &loop;
    }
  }
  if (best)
    for (int v : *best) outer[v] = true;
  return outer;
}

std::vector<int> planCorners(const TriMesh& plan, double angle_deg) {
  std::vector<int> corners;
  const double cos_limit = std::cos(angle_deg * M_PI / 180);
  for (const auto& loop : boundaryLoops(plan)) {
    const size_t n = loop.size();
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d in = xy(plan, loop[k]) - xy(plan, loop[(k + n - 1) % n]);
      const Eigen::Vector2d out = xy(plan, loop[(k + 1) % n]) - xy(plan, loop[k]);
      if (in.dot(out) < cos_limit * in.norm() * out.norm()) corners.push_back(loop[k]);
    }
  }
  std::sort(corners.begin(), corners.end());
  return corners;
}

int nearestVertex(const TriMesh& plan, double x, double y) {
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (const auto& v : plan.vertices()) {
    const auto& p = plan.point(v);
    const double d2 = (p[0] - x) * (p[0] - x) + (p[1] - y) * (p[1] - y);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = v.idx();
    }
  }
  if (best < 0) throw Error("the plan has no vertices");
  return best;
}

ResolvedSupports resolveSupports(const TriMesh& plan, const SupportSpec& spec, const std::vector<bool>& also) {
  const int n = static_cast<int>(plan.n_vertices());
  if (!spec.segments.empty() || !spec.holes.empty())
    throw Error(std::string("supports.") + (spec.segments.empty() ? "holes" : "segments") +
                " names parts of an outline, but the plan is a mesh: give the plan as {\"outline\": ..., \"max_edge\": ...} "
                "or list the support vertices");
  if (!also.empty() && static_cast<int>(also.size()) != n)
    throw Error("supports: " + std::to_string(also.size()) + " extra support flags for " + std::to_string(n) + " vertices");
  ResolvedSupports out;
  out.support.assign(n, false);
  out.heights = Eigen::VectorXd::Zero(n);
  if (spec.boundary == BoundarySupports::All) out.support = boundaryVertices(plan);
  if (spec.boundary == BoundarySupports::Outer) out.support = outerBoundaryVertices(plan);
  if (spec.corners)
    for (int v : planCorners(plan)) out.support[v] = true;
  for (size_t v = 0; v < also.size(); ++v)
    if (also[v]) out.support[v] = true;

  std::vector<bool> listed(n, false);
  for (size_t k = 0; k < spec.vertices.size(); ++k) {
    const int id = spec.vertices[k];
    if (id < 0 || id >= n)
      throw Error("supports.vertices[" + std::to_string(k) + "] = " + std::to_string(id) +
                  " is not a vertex of the plan (ids are 0-based, the plan has " + std::to_string(n) +
                  " vertices)");
    if (listed[id])
      throw Error("supports.vertices lists vertex " + std::to_string(id) + " twice; list each support once");
    listed[id] = true;
    out.support[id] = true;
  }
  std::vector<int> point_vertex(spec.points.size(), -1);
  for (size_t k = 0; k < spec.points.size(); ++k) {
    const auto& p = spec.points[k];
    const std::string where = "supports.points[" + std::to_string(k) + "]";
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || (p.z && !std::isfinite(*p.z)))
      throw Error(where + " has a non-finite coordinate");
    const int id = nearestVertex(plan, p.x, p.y);
    if (listed[id])
      throw Error(where + " snaps to vertex " + std::to_string(id) +
                  ", which is already listed as a support; give each pillar once (points far enough apart)");
    listed[id] = true;
    out.support[id] = true;
    point_vertex[k] = id;
  }
  for (const auto& [id, z] : spec.heights) {
    if (id < 0 || id >= n)
      throw Error("supports.heights: \"" + std::to_string(id) + "\" is not a vertex of the plan (the plan has " +
                  std::to_string(n) + " vertices)");
    if (!out.support[id])
      throw Error("supports.heights gives a height for vertex " + std::to_string(id) +
                  ", which is not a support; add it to supports.vertices or remove the height");
    if (!std::isfinite(z))
      throw Error("supports.heights[\"" + std::to_string(id) + "\"] is not a finite number");
    out.heights[id] = z;
  }
  for (size_t k = 0; k < spec.points.size(); ++k)
    if (spec.points[k].z) out.heights[point_vertex[k]] = *spec.points[k].z;
  for (bool s : out.support) out.count += s ? 1 : 0;
  if (out.count == 0)
    throw Error("no supports: a shell needs at least one support; use \"supports\": \"boundary\"");
  if (out.count == n)
    throw Error("every vertex of the plan is a support (" + std::to_string(n) +
                " vertices): nothing is left to form-find; support fewer vertices or refine the plan");
  return out;
}

}  // namespace ff
