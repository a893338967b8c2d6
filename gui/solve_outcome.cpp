#include "gui/solve_outcome.h"

#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"

namespace ffgui {

ForceDiagram computeForceDiagram(const ff::ResultFolder& result) {
  ForceDiagram diagram;
  if (!result.has_solve_data || result.numFaces() == 0) return diagram;
  Eigen::MatrixX3d plan = result.V;
  plan.col(2).setZero();
  const ff::TriMesh mesh = ff::buildMesh(plan, result.F);
  const ff::WeightedTriangulation wt(mesh);
  const Eigen::VectorXd& w = result.weight;
  const Eigen::MatrixX3d c = wt.dualVertices(w);
  const Eigen::VectorXd d = wt.edgeSplits(w);
  const Eigen::VectorXd lstar = wt.dualLengths(w);
  const Eigen::MatrixX3i& fe = wt.faceEdges();
  const int E = wt.numEdges();
  std::vector<int> f0(E, -1), f1(E, -1);
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = fe(f, k);
      (f0[e] < 0 ? f0[e] : f1[e]) = f;
    }
  const double mean_edge = E > 0 ? wt.edgeLengths().mean() : 1.0;
  diagram.segments.reserve(E);
  diagram.negative.reserve(E);
  for (int e = 0; e < E; ++e) {
    if (f0[e] < 0) continue;
    const QPointF a(c(f0[e], 0), c(f0[e], 1));
    QPointF b;
    if (f1[e] >= 0) {
      b = QPointF(c(f1[e], 0), c(f1[e], 1));
    } else {
      const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
      const Eigen::Vector3d xi = wt.positions().row(i), xj = wt.positions().row(j);
      const Eigen::Vector3d p = xi + d[e] * (xj - xi) / wt.edgeLengths()[e];
      b = QPointF(p[0], p[1]);
    }
    diagram.segments.emplace_back(a, b);
    // As the report counts tension edges: l* < -1e-13 mean edge length, a free endpoint.
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const bool free_end = result.support.size() != result.numVertices() || !result.support[i] || !result.support[j];
    const bool neg = free_end && lstar[e] < -1e-13 * mean_edge;
    diagram.negative.push_back(neg);
    diagram.negative_count += neg;
  }
  return diagram;
}

}  // namespace ffgui
