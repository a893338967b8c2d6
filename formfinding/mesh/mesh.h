#pragma once
// The triangle mesh type of the whole product: OpenMesh connectivity with double-precision points
// (OpenMesh's default traits store float, which caps residuals near 1e-7).
//
// Vertex, edge and face indices are OpenMesh's (0-based, dense). Per-element data (weights, loads,
// supports) live in Eigen vectors indexed by those indices, never as mesh properties.
// Faces are counter-clockwise seen from the side their normal points to.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ff {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

inline Eigen::Vector3d toEigen(const OpenMesh::Vec3d& p) { return {p[0], p[1], p[2]}; }
inline OpenMesh::Vec3d toOpenMesh(const Eigen::Vector3d& p) { return {p[0], p[1], p[2]}; }

// #V x 3 positions and #F x 3 vertex indices (ccw), in the mesh's own order.
Eigen::MatrixX3d vertexMatrix(const TriMesh& mesh);
Eigen::MatrixX3i faceMatrix(const TriMesh& mesh);
// #E x 2 vertex indices of every edge, in the mesh's edge order, the smaller index first.
Eigen::MatrixX2i edgeMatrix(const TriMesh& mesh);

// Builds a mesh from raw arrays keeping vertex and face order. Throws ff::Error when OpenMesh
// refuses a face (non-manifold or inconsistently oriented); validateTriangles() first gives the
// precise reason.
TriMesh buildMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// Sum of triangle areas (3D areas for a surface, plan area for a planar mesh).
double meshArea(const TriMesh& mesh);

}  // namespace ff
