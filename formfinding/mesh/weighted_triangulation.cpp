#include "formfinding/mesh/weighted_triangulation.h"

#include <cmath>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/laplacian.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

WeightedTriangulation::WeightedTriangulation(const TriMesh& mesh) {
  num_vertices_ = static_cast<int>(mesh.n_vertices());
  const int nf = static_cast<int>(mesh.n_faces());
  const int ne = static_cast<int>(mesh.n_edges());
  positions_ = vertexMatrix(mesh);

  edges_ = edgeMatrix(mesh);
  boundary_edge_.assign(ne, false);
  lengths_.resize(ne);
  squared_lengths_.resize(ne);
  for (auto e : mesh.edges()) {
    const int a = edges_(e.idx(), 0), b = edges_(e.idx(), 1);
    boundary_edge_[e.idx()] = mesh.is_boundary(e);
    squared_lengths_[e.idx()] = (positions_.row(b) - positions_.row(a)).squaredNorm();
    lengths_[e.idx()] = std::sqrt(squared_lengths_[e.idx()]);
  }
  boundary_vertex_.assign(num_vertices_, false);
  for (auto v : mesh.vertices()) boundary_vertex_[v.idx()] = mesh.is_boundary(v);

  faces_.resize(nf, 3);
  face_edges_.resize(nf, 3);
  cot_.resize(nf, 3);
  face_areas_.resize(nf);
  normals_.resize(nf, 3);
  for (auto f : mesh.faces()) {
    const int fi = f.idx();
    // Start at the halfedge leaving the face's first vertex, so faces() rows equal faceMatrix().
    auto h0 = mesh.halfedge_handle(f);
    const auto first = *mesh.cfv_begin(f);
    while (mesh.from_vertex_handle(h0) != first) h0 = mesh.next_halfedge_handle(h0);
    auto h1 = mesh.next_halfedge_handle(h0);
    auto h2 = mesh.next_halfedge_handle(h1);
    faces_(fi, 0) = mesh.from_vertex_handle(h0).idx();
    faces_(fi, 1) = mesh.to_vertex_handle(h0).idx();
    faces_(fi, 2) = mesh.to_vertex_handle(h1).idx();
    // Halfedge h0 runs v0 -> v1, opposite corner 2; h1 opposite corner 0; h2 opposite corner 1.
    face_edges_(fi, 2) = mesh.edge_handle(h0).idx();
    face_edges_(fi, 0) = mesh.edge_handle(h1).idx();
    face_edges_(fi, 1) = mesh.edge_handle(h2).idx();
    const Eigen::Vector3d p[3] = {positions_.row(faces_(fi, 0)), positions_.row(faces_(fi, 1)),
                                  positions_.row(faces_(fi, 2))};
    const Eigen::Vector3d n = triangleNormal(p[0], p[1], p[2]);
    const double twice_area = n.norm();
    const double scale = (p[1] - p[0]).squaredNorm() + (p[2] - p[1]).squaredNorm() + (p[0] - p[2]).squaredNorm();
    if (!(twice_area > 1e-14 * scale))
      throw Error("face " + std::to_string(fi) + " (vertices " + std::to_string(faces_(fi, 0)) + " " +
                  std::to_string(faces_(fi, 1)) + " " + std::to_string(faces_(fi, 2)) +
                  ") is degenerate (zero area): remove or re-mesh it");
    face_areas_[fi] = 0.5 * twice_area;
    normals_.row(fi) = (n / twice_area).transpose();
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = p[(c + 1) % 3] - p[c], v = p[(c + 2) % 3] - p[c];
      cot_(fi, c) = u.dot(v) / twice_area;
    }
  }
}

Eigen::MatrixX3d WeightedTriangulation::heights(const Eigen::VectorXd& w) const {
  Eigen::MatrixX3d h(numFaces(), 3);
  for (int f = 0; f < numFaces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;  // edge ab opposite corner c
      const double l = lengths_[face_edges_(f, c)];
      const double wa = w[faces_(f, a)], wb = w[faces_(f, b)], wc = w[faces_(f, c)];
      // Eq. 3 with i = a, j = b, k = c: cot at i multiplies (w_j - w_k), cot at j (w_i - w_k).
      h(f, c) = 0.5 * l * cot_(f, c) + (cot_(f, a) * (wb - wc) + cot_(f, b) * (wa - wc)) / (2 * l);
    }
  }
  return h;
}

Eigen::VectorXd WeightedTriangulation::edgeSplits(const Eigen::VectorXd& w) const {
  Eigen::VectorXd d(numEdges());
  for (int e = 0; e < numEdges(); ++e)
    d[e] = (squared_lengths_[e] + w[edges_(e, 0)] - w[edges_(e, 1)]) / (2 * lengths_[e]);
  return d;
}

void WeightedTriangulation::dualLengthsAndAreas(const Eigen::VectorXd& w, Eigen::VectorXd& ls,
                                                Eigen::VectorXd& areas) const {
  ls.setZero(numEdges());
  areas.setZero(num_vertices_);
  for (int f = 0; f < numFaces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const int e = face_edges_(f, c);
      const double l = lengths_[e];
      const int va = faces_(f, a), vb = faces_(f, b), vc = faces_(f, c);
      const double h = 0.5 * l * cot_(f, c) + (cot_(f, a) * (w[vb] - w[vc]) + cot_(f, b) * (w[va] - w[vc])) / (2 * l);
      const double dab = (squared_lengths_[e] + w[va] - w[vb]) / (2 * l);
      ls[e] += h;
      areas[va] += 0.5 * dab * h;
      areas[vb] += 0.5 * (l - dab) * h;
    }
  }
}

Eigen::VectorXd WeightedTriangulation::dualLengths(const Eigen::VectorXd& w) const {
  Eigen::VectorXd ls, areas;
  dualLengthsAndAreas(w, ls, areas);
  return ls;
}

Eigen::VectorXd WeightedTriangulation::stars(const Eigen::VectorXd& w) const {
  return dualLengths(w).cwiseQuotient(lengths_);
}

Eigen::VectorXd WeightedTriangulation::dualAreas(const Eigen::VectorXd& w) const {
  Eigen::VectorXd ls, areas;
  dualLengthsAndAreas(w, ls, areas);
  return areas;
}

Eigen::SparseMatrix<double> WeightedTriangulation::dualLengthJacobian() const {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(9 * numFaces());
  for (int f = 0; f < numFaces(); ++f) {
    for (int c = 0; c < 3; ++c) {
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      const int e = face_edges_(f, c);
      const double inv = 1.0 / (2 * lengths_[e]);
      t.emplace_back(e, faces_(f, a), cot_(f, b) * inv);
      t.emplace_back(e, faces_(f, b), cot_(f, a) * inv);
      t.emplace_back(e, faces_(f, c), -(cot_(f, a) + cot_(f, b)) * inv);
    }
  }
  Eigen::SparseMatrix<double> J(numEdges(), num_vertices_);
  J.setFromTriplets(t.begin(), t.end());
  return J;
}

Eigen::MatrixX3d WeightedTriangulation::dualVertices(const Eigen::VectorXd& w) const {
  Eigen::MatrixX3d c(numFaces(), 3);
  for (int f = 0; f < numFaces(); ++f) {
    const Eigen::Vector3d n = normals_.row(f).transpose();
    const int i = faces_(f, 0);
    const Eigen::Vector3d xi = positions_.row(i).transpose();
    // Eq. 6: (c - x_i) . e_ip = (l_ip^2 + w_i - w_p) / 2 for p in {j, k}; the solution pairs each
    // coefficient with the in-plane normal of the other edge ((n x e_ik) . e_ij = -2a).
    const Eigen::Vector3d eij = positions_.row(faces_(f, 1)).transpose() - xi;
    const Eigen::Vector3d eik = positions_.row(faces_(f, 2)).transpose() - xi;
    const double A = eij.squaredNorm() + w[i] - w[faces_(f, 1)];
    const double B = eik.squaredNorm() + w[i] - w[faces_(f, 2)];
    const Eigen::Vector3d sum = B * n.cross(eij) - A * n.cross(eik);
    c.row(f) = (xi + sum / (4 * face_areas_[f])).transpose();
  }
  return c;
}

Eigen::MatrixX3d WeightedTriangulation::circumcenters() const {
  return dualVertices(Eigen::VectorXd::Zero(num_vertices_));
}

WeightedTriangulation::DualSegments WeightedTriangulation::dualSegments(const Eigen::VectorXd& w) const {
  const Eigen::MatrixX3d c = dualVertices(w);
  const Eigen::VectorXd d = edgeSplits(w);
  const int ne = numEdges();
  std::vector<int> f0(ne, -1), f1(ne, -1);  // the faces of each edge, lower-numbered first
  for (int f = 0; f < numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = face_edges_(f, k);
      (f0[e] < 0 ? f0[e] : f1[e]) = f;
    }
  DualSegments s;
  s.from.resize(ne, 3);
  s.to.resize(ne, 3);
  for (int e = 0; e < ne; ++e) {
    s.from.row(e) = c.row(f0[e]);
    if (f1[e] >= 0) {
      s.to.row(e) = c.row(f1[e]);
    } else {
      const Eigen::Vector3d xi = positions_.row(edges_(e, 0)), xj = positions_.row(edges_(e, 1));
      s.to.row(e) = (xi + d[e] * (xj - xi) / lengths_[e]).transpose();
    }
  }
  return s;
}

Eigen::MatrixX3d WeightedTriangulation::dualVerticesFromGradient(const Eigen::VectorXd& w) const {
  Eigen::MatrixX3d c = circumcenters();
  for (int f = 0; f < numFaces(); ++f) {
    const Eigen::Vector3d n = normals_.row(f).transpose();
    Eigen::Vector3d grad = Eigen::Vector3d::Zero();
    for (int q = 0; q < 3; ++q) {  // grad psi_i = e_jk^perp / (2 a)
      const Eigen::Vector3d ejk =
          positions_.row(faces_(f, (q + 2) % 3)).transpose() - positions_.row(faces_(f, (q + 1) % 3)).transpose();
      grad += w[faces_(f, q)] * n.cross(ejk) / (2 * face_areas_[f]);
    }
    c.row(f) -= 0.5 * grad.transpose();
  }
  return c;
}

Eigen::SparseMatrix<double> WeightedTriangulation::laplacian(const Eigen::VectorXd& w) const {
  LaplacianAssembler assembler(edges_, num_vertices_);
  Eigen::SparseMatrix<double> L;
  assembler.assemble(stars(w), L);
  return L;
}

double WeightedTriangulation::dualMetricMargin(const Eigen::VectorXd& w, int* worst_edge) const {
  double margin = 1.0;
  int worst = -1;
  for (int e = 0; e < numEdges(); ++e) {
    const double m = (squared_lengths_[e] - std::abs(w[edges_(e, 0)] - w[edges_(e, 1)])) / squared_lengths_[e];
    if (m < margin || worst < 0) {
      margin = m;
      worst = e;
    }
  }
  if (worst_edge) *worst_edge = worst;
  return margin;
}

bool WeightedTriangulation::satisfiesDualMetric(const Eigen::VectorXd& w) const {
  for (int e = 0; e < numEdges(); ++e)
    if (std::abs(w[edges_(e, 0)] - w[edges_(e, 1)]) > squared_lengths_[e]) return false;
  return true;
}

}  // namespace ff
