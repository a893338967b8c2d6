#include "formfinding/mesh/mesh.h"

#include <algorithm>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

Eigen::MatrixX3d vertexMatrix(const TriMesh& mesh) {
  Eigen::MatrixX3d V(mesh.n_vertices(), 3);
  for (auto v : mesh.vertices()) V.row(v.idx()) = toEigen(mesh.point(v)).transpose();
  return V;
}

Eigen::MatrixX3i faceMatrix(const TriMesh& mesh) {
  Eigen::MatrixX3i F(mesh.n_faces(), 3);
  for (auto f : mesh.faces()) {
    int c = 0;
    for (auto v : mesh.fv_range(f)) F(f.idx(), c++) = v.idx();
  }
  return F;
}

Eigen::MatrixX2i edgeMatrix(const TriMesh& mesh) {
  Eigen::MatrixX2i E(mesh.n_edges(), 2);
  for (auto e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    const int a = mesh.from_vertex_handle(h).idx(), b = mesh.to_vertex_handle(h).idx();
    E(e.idx(), 0) = std::min(a, b);
    E(e.idx(), 1) = std::max(a, b);
  }
  return E;
}

TriMesh buildMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  TriMesh mesh;
  mesh.reserve(V.rows(), 3 * F.rows(), F.rows());
  for (Eigen::Index i = 0; i < V.rows(); ++i) mesh.add_vertex(TriMesh::Point(V(i, 0), V(i, 1), V(i, 2)));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      if (F(f, c) < 0 || F(f, c) >= V.rows())
        throw Error("face " + std::to_string(f) + " refers to vertex " + std::to_string(F(f, c)) +
                    ", which does not exist (the mesh has " + std::to_string(V.rows()) + " vertices)");
    auto h = mesh.add_face(TriMesh::VertexHandle(F(f, 0)), TriMesh::VertexHandle(F(f, 1)),
                           TriMesh::VertexHandle(F(f, 2)));
    if (!h.is_valid())
      throw Error("face " + std::to_string(f) + " (" + std::to_string(F(f, 0)) + " " + std::to_string(F(f, 1)) +
                  " " + std::to_string(F(f, 2)) +
                  ") makes the mesh non-manifold or flips its orientation: repair the mesh (e.g. in MeshLab)");
  }
  return mesh;
}

double meshArea(const TriMesh& mesh) {
  double area = 0;
  for (auto f : mesh.faces()) {
    auto h = mesh.halfedge_handle(f);
    const auto& a = mesh.point(mesh.from_vertex_handle(h));
    const auto& b = mesh.point(mesh.to_vertex_handle(h));
    const auto& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    area += triangleArea(toEigen(a), toEigen(b), toEigen(c));
  }
  return area;
}

}  // namespace ff
