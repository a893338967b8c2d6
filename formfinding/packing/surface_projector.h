#pragma once
// Closest points on a reference triangle mesh (CGAL AABB trees, O(log #F) per query after an
// O(#F log #F) build) and on its boundary curves (the polylines of its boundary edges). Used to
// keep packed / well-centred vertices on the shell: interior vertices on the surface, boundary
// vertices sliding along the boundary curves.
// The reference may be open or closed, any genus; it is copied (the projector owns its geometry).
// Construction throws ff::Error for an empty reference or non-finite coordinates.
#include <Eigen/Core>
#include <memory>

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
    int segment = -1;         // index of the reference boundary edge
    double distance = 0;
  };

  SurfaceHit closestPoint(const Eigen::Vector3d& p) const;
  bool hasBoundary() const;
  // Throws ff::Error when the reference has no boundary.
  CurveHit closestBoundaryPoint(const Eigen::Vector3d& p) const;

  // Diagonal of the reference's axis-aligned bounding box (the unit of `hausdorff`).
  double boundingBoxDiagonal() const;
  // Unit normal of reference face f.
  Eigen::Vector3d faceNormal(int f) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ff
