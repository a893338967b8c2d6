#include "formfinding/packing/surface_projector.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

namespace {
using K = CGAL::Simple_cartesian<double>;
using Triangle = K::Triangle_3;
using Segment = K::Segment_3;
using TriangleIt = std::vector<Triangle>::const_iterator;
using SegmentIt = std::vector<Segment>::const_iterator;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, TriangleIt>>>;
using SegmentTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_segment_primitive<K, SegmentIt>>>;

K::Point_3 toPoint(const Eigen::Vector3d& p) { return {p[0], p[1], p[2]}; }
Eigen::Vector3d toVector(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

// The closest point to p on the primitives of `tree` (built over `items`), the index of its
// primitive in `items`, and its distance from p.
struct Closest {
  Eigen::Vector3d point;
  int index;
  double distance;
};
template <class Tree, class Items>
Closest closest(const Tree& tree, const Items& items, const Eigen::Vector3d& p) {
  const auto r = tree.closest_point_and_primitive(toPoint(p));
  const Eigen::Vector3d point = toVector(r.first);
  return {point, static_cast<int>(r.second - items.cbegin()), (point - p).norm()};
}
}  // namespace

struct SurfaceProjector::Impl {
  std::vector<Triangle> triangles;
  std::vector<Segment> segments;
  std::vector<Eigen::Vector3d> normals, tangents;
  std::vector<std::array<int, 2>> segment_ends;  // reference vertex ids of each boundary segment
  std::vector<Eigen::Vector3d> segment_outward;  // unit, in its face's plane, away from the face
  std::vector<int> segment_face;
  std::vector<Eigen::Vector3d> points;           // reference vertex positions
  TriangleTree tree;
  SegmentTree segment_tree;
  std::vector<Triangle> skirt;
  std::vector<Eigen::Vector3d> skirt_normals;
  TriangleTree skirt_tree;
  double diagonal = 0;
};

SurfaceProjector::SurfaceProjector(const TriMesh& reference) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (reference.n_faces() == 0) throw Error("the reference mesh has no faces; give a triangle mesh of the surface");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (auto v : reference.vertices()) {
    const Eigen::Vector3d p = toEigen(reference.point(v));
    if (!p.allFinite())
      throw Error("reference vertex " + std::to_string(v.idx()) + " has a non-finite coordinate; fix the reference");
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  m.diagonal = (hi - lo).norm();
  m.triangles.reserve(reference.n_faces());
  m.normals.reserve(reference.n_faces());
  for (auto f : reference.faces()) {
    Eigen::Vector3d p[3];
    int c = 0;
    for (auto v : reference.fv_range(f)) p[c++] = toEigen(reference.point(v));
    m.triangles.emplace_back(toPoint(p[0]), toPoint(p[1]), toPoint(p[2]));
    const Eigen::Vector3d n = triangleNormal(p[0], p[1], p[2]);
    m.normals.push_back(n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero());
  }
  for (auto v : reference.vertices()) m.points.push_back(toEigen(reference.point(v)));
  for (auto e : reference.edges()) {
    if (!reference.is_boundary(e)) continue;
    const auto h = reference.halfedge_handle(e, 0);
    const int ia = reference.from_vertex_handle(h).idx(), ib = reference.to_vertex_handle(h).idx();
    const Eigen::Vector3d a = m.points[ia], b = m.points[ib];
    if ((b - a).norm() == 0) continue;
    const auto inner = reference.is_boundary(h) ? reference.opposite_halfedge_handle(h) : h;  // the face's side
    const int f = reference.face_handle(inner).idx();
    const Eigen::Vector3d c = m.points[reference.to_vertex_handle(reference.next_halfedge_handle(inner)).idx()];
    Eigen::Vector3d out = m.normals[f].cross(b - a);
    if (out.dot(c - a) > 0) out = -out;
    m.segments.emplace_back(toPoint(a), toPoint(b));
    m.tangents.push_back((b - a).normalized());
    m.segment_ends.push_back({ia, ib});
    m.segment_outward.push_back(out.norm() > 0 ? Eigen::Vector3d(out.normalized()) : Eigen::Vector3d::Zero());
    m.segment_face.push_back(f);
  }
  m.tree.insert(m.triangles.cbegin(), m.triangles.cend());
  m.tree.accelerate_distance_queries();
  if (!m.segments.empty()) {
    m.segment_tree.insert(m.segments.cbegin(), m.segments.cend());
    m.segment_tree.accelerate_distance_queries();
  }
}

SurfaceProjector::~SurfaceProjector() = default;
SurfaceProjector::SurfaceProjector(SurfaceProjector&&) noexcept = default;
SurfaceProjector& SurfaceProjector::operator=(SurfaceProjector&&) noexcept = default;

SurfaceProjector::SurfaceHit SurfaceProjector::closestReferencePoint(const Eigen::Vector3d& p) const {
  const Closest c = closest(impl_->tree, impl_->triangles, p);
  return SurfaceHit{c.point, impl_->normals[c.index], c.index, c.distance};
}

SurfaceProjector::SurfaceHit SurfaceProjector::closestPoint(const Eigen::Vector3d& p) const {
  SurfaceHit hit = closestReferencePoint(p);
  if (impl_->skirt.empty() || hit.distance == 0) return hit;
  const Closest c = closest(impl_->skirt_tree, impl_->skirt, p);
  if (c.distance < hit.distance) hit = SurfaceHit{c.point, impl_->skirt_normals[c.index], -1, c.distance};
  return hit;
}

int SurfaceProjector::numBoundarySegments() const { return static_cast<int>(impl_->segments.size()); }

// The boundary segments within `radius` of a point: from each point's closest segment, a walk along
// the boundary through segment ends while the segments stay within reach.
std::vector<int> SurfaceProjector::segmentsNear(const std::vector<Eigen::Vector3d>& points, double radius) const {
  const Impl& m = *impl_;
  std::unordered_map<int, std::vector<int>> at_end;  // reference vertex -> its boundary segments
  for (int k = 0; k < numBoundarySegments(); ++k)
    for (int end : m.segment_ends[k]) at_end[end].push_back(k);
  std::vector<char> chosen(m.segments.size(), 0);
  std::vector<int> out, stack;
  for (const Eigen::Vector3d& p : points) {
    stack.assign(1, closestBoundaryPoint(p).segment);
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      if (chosen[k] || std::sqrt(CGAL::to_double(CGAL::squared_distance(m.segments[k], toPoint(p)))) > radius) continue;
      chosen[k] = 1;
      out.push_back(k);
      for (int end : m.segment_ends[k])
        for (int next : at_end[end]) stack.push_back(next);
    }
  }
  return out;
}

void SurfaceProjector::extendNear(const std::vector<Eigen::Vector3d>& points, double radius, double width) {
  Impl& m = *impl_;
  if (!(width > 0)) throw Error("the reference's skirt width must be > 0, not " + std::to_string(width));
  const std::vector<int> segments = points.empty() ? std::vector<int>{} : segmentsNear(points, radius);
  std::unordered_map<int, Eigen::Vector3d> outward;  // per segment end: the sum of its segments' directions
  for (int k : segments) {
    for (int end : m.segment_ends[k]) {
      auto [it, fresh] = outward.try_emplace(end, Eigen::Vector3d::Zero());
      it->second += m.segment_outward[k];
    }
  }
  m.skirt.clear();
  m.skirt_normals.clear();
  for (int k : segments) {
    const auto [ia, ib] = m.segment_ends[k];
    const Eigen::Vector3d a = m.points[ia], b = m.points[ib];
    const Eigen::Vector3d a2 = a + width * outward[ia].normalized(), b2 = b + width * outward[ib].normalized();
    const Eigen::Vector3d n = m.normals[m.segment_face[k]];
    for (const auto& t : {std::array<Eigen::Vector3d, 3>{a, b, b2}, std::array<Eigen::Vector3d, 3>{a, b2, a2}}) {
      const Eigen::Vector3d tn = triangleNormal(t[0], t[1], t[2]);
      if (!(tn.norm() > 0)) continue;
      m.skirt.emplace_back(toPoint(t[0]), toPoint(t[1]), toPoint(t[2]));
      m.skirt_normals.push_back(tn.dot(n) >= 0 ? Eigen::Vector3d(tn.normalized()) : Eigen::Vector3d(-tn.normalized()));
    }
  }
  m.skirt_tree.clear();
  if (!m.skirt.empty()) {
    m.skirt_tree.insert(m.skirt.cbegin(), m.skirt.cend());
    m.skirt_tree.accelerate_distance_queries();
  }
}

bool SurfaceProjector::hasBoundary() const { return !impl_->segments.empty(); }

SurfaceProjector::CurveHit SurfaceProjector::closestBoundaryPoint(const Eigen::Vector3d& p) const {
  if (impl_->segments.empty())
    throw Error("the reference surface has no boundary, so boundary vertices cannot slide on it; give a reference with the same boundary");
  const Closest c = closest(impl_->segment_tree, impl_->segments, p);
  return CurveHit{c.point, impl_->tangents[c.index], impl_->segment_outward[c.index], c.index, c.distance};
}

double SurfaceProjector::boundingBoxDiagonal() const { return impl_->diagonal; }
Eigen::Vector3d SurfaceProjector::faceNormal(int f) const { return impl_->normals[f]; }

}  // namespace ff
