#include "formfinding/packing/surface_projector.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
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
  TriangleTree tree;
  SegmentTree segment_tree;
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
  for (auto e : reference.edges()) {
    if (!reference.is_boundary(e)) continue;
    auto h = reference.halfedge_handle(e, 0);
    const Eigen::Vector3d a = toEigen(reference.point(reference.from_vertex_handle(h)));
    const Eigen::Vector3d b = toEigen(reference.point(reference.to_vertex_handle(h)));
    if ((b - a).norm() == 0) continue;
    m.segments.emplace_back(toPoint(a), toPoint(b));
    m.tangents.push_back((b - a).normalized());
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

SurfaceProjector::SurfaceHit SurfaceProjector::closestPoint(const Eigen::Vector3d& p) const {
  const Closest c = closest(impl_->tree, impl_->triangles, p);
  return SurfaceHit{c.point, impl_->normals[c.index], c.index, c.distance};
}

bool SurfaceProjector::hasBoundary() const { return !impl_->segments.empty(); }

SurfaceProjector::CurveHit SurfaceProjector::closestBoundaryPoint(const Eigen::Vector3d& p) const {
  if (impl_->segments.empty())
    throw Error("the reference surface has no boundary, so boundary vertices cannot slide on it; give a reference with the same boundary");
  const Closest c = closest(impl_->segment_tree, impl_->segments, p);
  return CurveHit{c.point, impl_->tangents[c.index], c.index, c.distance};
}

double SurfaceProjector::boundingBoxDiagonal() const { return impl_->diagonal; }
Eigen::Vector3d SurfaceProjector::faceNormal(int f) const { return impl_->normals[f]; }

}  // namespace ff
