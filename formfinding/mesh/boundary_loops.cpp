#include "formfinding/mesh/boundary_loops.h"

namespace ff {

std::vector<std::vector<int>> boundaryLoops(const TriMesh& mesh) {
  std::vector<std::vector<int>> loops;
  std::vector<char> seen(mesh.n_halfedges(), 0);
  for (auto h0 : mesh.halfedges()) {
    if (!mesh.is_boundary(h0) || seen[h0.idx()]) continue;
    loops.emplace_back();
    for (auto h = h0; !seen[h.idx()]; h = mesh.next_halfedge_handle(h)) {
      seen[h.idx()] = 1;
      loops.back().push_back(mesh.from_vertex_handle(h).idx());
    }
  }
  return loops;
}

double loopDoubleArea(const TriMesh& mesh, const std::vector<int>& loop) {
  double a = 0;
  for (size_t k = 0; k < loop.size(); ++k) {
    const auto& p = mesh.point(TriMesh::VertexHandle(loop[k]));
    const auto& q = mesh.point(TriMesh::VertexHandle(loop[(k + 1) % loop.size()]));
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

}  // namespace ff
