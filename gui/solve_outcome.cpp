#include "gui/solve_outcome.h"

#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/tension_rule.h"

namespace ffgui {

ForceDiagram computeForceDiagram(const ff::ResultFolder& result) {
  ForceDiagram diagram;
  if (!result.has_solve_data || result.numFaces() == 0) return diagram;
  Eigen::MatrixX3d plan = result.positions;
  plan.col(2).setZero();
  const ff::TriMesh mesh = ff::buildMesh(plan, result.faces);
  const ff::WeightedTriangulation wt(mesh);
  const Eigen::VectorXd& w = result.weights;
  const ff::WeightedTriangulation::DualSegments segments = wt.dualSegments(w);
  const Eigen::VectorXd lstar = wt.dualLengths(w);
  const int E = wt.numEdges();
  const double allowance = ff::tensionAllowance(E > 0 ? wt.edgeLengths().mean() : 1.0);
  diagram.segments.reserve(E);
  diagram.negative.reserve(E);
  for (int e = 0; e < E; ++e) {
    diagram.segments.emplace_back(QPointF(segments.from(e, 0), segments.from(e, 1)),
                                  QPointF(segments.to(e, 0), segments.to(e, 1)));
    // As the report counts tension edges (the library's tension rule).
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const bool free_end = result.support.size() != static_cast<size_t>(result.numVertices()) || !result.support[i] || !result.support[j];
    const bool neg = ff::isTensionEdge(lstar[e], free_end, allowance);
    diagram.negative.push_back(neg);
    diagram.negative_count += neg;
  }
  return diagram;
}

}  // namespace ffgui
