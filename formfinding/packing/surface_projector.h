#pragma once
// Closest points on a reference triangle mesh (CGAL AABB trees, O(log #F) per query after an
// O(#F log #F) build) and on its boundary curves (the polylines of its boundary edges). Used to
// keep packed / well-centred vertices on the shell: interior vertices on the surface, boundary
// vertices sliding along the boundary curves.
// The reference may be open or closed, any genus; it is copied (the projector owns its geometry).
// Construction throws ff::Error for an empty reference or non-finite coordinates.
// A surface that ends at a free edge can be extended beyond chosen boundary segments by a skirt
// (extendNear): closestPoint then also finds points on it, so a vertex on a free edge may move
// outward in the surface's tangent plane instead of being clamped to the edge. The boundary curves
// and closestReferencePoint stay those of the reference itself.
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

class SurfaceProjector {
 public:
  explicit SurfaceProjector(const TriMesh& reference);
  ~SurfaceProjector();
  SurfaceProjector(SurfaceProjector&&) noexcept;
  SurfaceProjector& operator=(SurfaceProjector&&) noexcept;

  struct SurfaceHit {
    Eigen::Vector3d point;   // closest point on the reference
    Eigen::Vector3d normal;  // unit normal of the reference face containing it (face orientation)
    int face = -1;
    double distance = 0;
  };
  struct CurveHit {
    Eigen::Vector3d point;    // closest point on the boundary polylines
    Eigen::Vector3d tangent;  // unit direction of the boundary segment containing it
    Eigen::Vector3d outward;  // unit, in the plane of the segment's face, away from that face
    int segment = -1;         // index of the reference boundary edge
    double distance = 0;
  };

  // On the reference or its skirt (extendNear).
  SurfaceHit closestPoint(const Eigen::Vector3d& p) const;
  // On the reference itself (the skirt ignored).
  SurfaceHit closestReferencePoint(const Eigen::Vector3d& p) const;
  bool hasBoundary() const;
  int numBoundarySegments() const;
  // Adds a skirt beyond every boundary segment within `radius` (a length) of one of `points`: the
  // quad from the segment outward by `width` (a length > 0) in the plane of the reference face on
  // that segment, the outward direction at a segment end averaged over the chosen segments there so
  // that neighbouring quads join. Skirt hits have face = -1 and their quad's normal. Replaces an
  // earlier skirt; no point, no skirt. Throws ff::Error for width <= 0 or a reference without boundary
  // when points are given.
  void extendNear(const std::vector<Eigen::Vector3d>& points, double radius, double width);
  // Throws ff::Error when the reference has no boundary.
  CurveHit closestBoundaryPoint(const Eigen::Vector3d& p) const;

  // Diagonal of the reference's axis-aligned bounding box (the unit of `hausdorff`).
  double boundingBoxDiagonal() const;
  // Unit normal of reference face f.
  Eigen::Vector3d faceNormal(int f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<int> segmentsNear(const std::vector<Eigen::Vector3d>& points, double radius) const;
};

}  // namespace ff
