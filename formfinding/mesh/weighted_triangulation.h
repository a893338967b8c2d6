#pragma once
// A weighted triangulation T^w (de Goes et al. 2014, §2.3): a triangle mesh (planar or 3D, open
// or closed, any genus) plus one real weight per vertex, and the orthogonal dual it defines.
//
// Conventions (../shared/DESIGN.md): face ijk counter-clockwise, e_ij = x_j - x_i, l_ij = |e_ij|.
// Power distance |c - x_i|^2 - w_i; weights are in length^2, dual lengths in length, dual areas in
// length^2. All quantities are intrinsic (lengths and angles), so 3D surfaces work unchanged.
//
//   d_ij  = (l_ij^2 + w_i - w_j) / (2 l_ij)                       (Eq. 2), d_ij + d_ji = l_ij
//   h     = signed distance of the dual vertex c_ijk to edge ij, positive towards k   (Eq. 3)
//   l*_ij = h_jki + h_imj, one term on a boundary edge              (Eq. 4)
//   a*_i  = 1/2 sum_j d_ij l*_ij, boundary cells clipped by the boundary, sum = mesh area (Eq. 5)
//   star_ij = l*_ij / l_ij (Eq. 10);  (Delta^w z)_i = sum_j star_ij (z_i - z_j)  (d0^T star_1 d0)
//
// The object precomputes the weight-independent geometry once (O(#F)); every weight-dependent
// query is O(#F) and allocation-free when given output storage. Weight vectors have size #V.
// Construction throws ff::Error naming the face when a triangle is degenerate (zero area).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "formfinding/mesh/mesh.h"

namespace ff {

class WeightedTriangulation {
 public:
  explicit WeightedTriangulation(const TriMesh& mesh);

  int numVertices() const { return num_vertices_; }
  int numEdges() const { return static_cast<int>(edges_.rows()); }
  int numFaces() const { return static_cast<int>(faces_.rows()); }

  // Connectivity. faces(): #F x 3 ccw vertex ids; edges(): #E x 2 with i < j, in OpenMesh edge
  // order; faceEdges(): #F x 3, the edge opposite corner c of face f.
  const Eigen::MatrixX3i& faces() const { return faces_; }
  const Eigen::MatrixX2i& edges() const { return edges_; }
  const Eigen::MatrixX3i& faceEdges() const { return face_edges_; }
  const std::vector<bool>& isBoundaryVertex() const { return boundary_vertex_; }
  const std::vector<bool>& isBoundaryEdge() const { return boundary_edge_; }

  // Weight-independent geometry: positions (#V x 3), edge lengths (#E), cotangent of the angle
  // at corner c (#F x 3), face areas (#F), unit face normals (#F x 3).
  const Eigen::MatrixX3d& positions() const { return positions_; }
  const Eigen::VectorXd& edgeLengths() const { return lengths_; }
  const Eigen::MatrixX3d& cotangents() const { return cot_; }
  const Eigen::VectorXd& faceAreas() const { return face_areas_; }
  const Eigen::MatrixX3d& faceNormals() const { return normals_; }
  double area() const { return face_areas_.sum(); }

  // #F x 3: h of the edge opposite corner c (Eq. 3).
  Eigen::MatrixX3d heights(const Eigen::VectorXd& w) const;
  // #E: d_ij for each edge (i, j) = edges().row(e), i < j; d_ji = l_ij - d_ij (Eq. 2).
  Eigen::VectorXd edgeSplits(const Eigen::VectorXd& w) const;
  // #E signed dual lengths l* (Eq. 4) and stars l*/l (Eq. 10).
  Eigen::VectorXd dualLengths(const Eigen::VectorXd& w) const;
  Eigen::VectorXd stars(const Eigen::VectorXd& w) const;
  // #V signed dual cell areas a* (Eq. 5).
  Eigen::VectorXd dualAreas(const Eigen::VectorXd& w) const;
  // Dual lengths and areas in one pass (the capacity solver's hot loop): outputs are resized.
  void dualLengthsAndAreas(const Eigen::VectorXd& w, Eigen::VectorXd& dual_lengths,
                           Eigen::VectorXd& dual_areas) const;

  // l* is affine in w: l*(w) = l*(0) + J w with this constant #E x #V Jacobian.
  Eigen::SparseMatrix<double> dualLengthJacobian() const;

  // #F x 3 dual vertex positions c_ijk: weighted circumcentres by Eq. 6, and by Eq. 1
  // (circumcentre minus half the gradient of the piecewise linear w); the two agree.
  Eigen::MatrixX3d dualVertices(const Eigen::VectorXd& w) const;
  Eigen::MatrixX3d dualVerticesFromGradient(const Eigen::VectorXd& w) const;
  Eigen::MatrixX3d circumcenters() const;

  // The orthogonal dual as one segment per edge (#E rows each, 3D points): edge e's segment runs
  // from the dual vertex of the lower-numbered face containing e to the dual vertex of its other
  // face, or on a boundary edge to the edge's power point x_i + d_ij e_ij / l_ij (i < j, Eq. 2).
  // Every segment is orthogonal to its edge (Prop. 1); on a planar mesh its length is |l*_e|
  // (on a boundary edge always). Drawn in the plan, it is the force diagram (the paper's Fig. 1).
  struct DualSegments {
    Eigen::MatrixX3d from, to;
  };
  DualSegments dualSegments(const Eigen::VectorXd& w) const;

  // The weighted Laplacian Delta^w (#V x #V, symmetric, rows sum to zero, PSD under Eq. 8).
  Eigen::SparseMatrix<double> laplacian(const Eigen::VectorXd& w) const;

  // Dual metric condition (Eq. 8): |w_i - w_j| <= l_ij^2 on every edge. The margin is
  // min_e (l_e^2 - |w_i - w_j|) / l_e^2 (>= 0 iff Eq. 8 holds); worst_edge receives its edge.
  bool satisfiesDualMetric(const Eigen::VectorXd& w) const;
  double dualMetricMargin(const Eigen::VectorXd& w, int* worst_edge = nullptr) const;

 private:
  int num_vertices_ = 0;
  Eigen::MatrixX3i faces_;
  Eigen::MatrixX2i edges_;
  Eigen::MatrixX3i face_edges_;
  std::vector<bool> boundary_vertex_, boundary_edge_;
  Eigen::MatrixX3d positions_;
  Eigen::VectorXd lengths_;
  Eigen::VectorXd squared_lengths_;
  Eigen::MatrixX3d cot_;
  Eigen::VectorXd face_areas_;
  Eigen::MatrixX3d normals_;
};

}  // namespace ff
