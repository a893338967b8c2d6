#include "gui/solve_outcome.h"

#include <unordered_map>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/force_diagram.h"
#include "formfinding/weights/tension_rule.h"

namespace ffgui {

namespace {

// edges.csv's dual length of every edge of wt (matched by vertex pair).
Eigen::VectorXd resultDualLengths(const ff::ResultFolder& result, const ff::WeightedTriangulation& wt) {
  const long long nv = wt.numVertices();
  std::unordered_map<long long, double> by_pair;
  by_pair.reserve(2 * result.edges.rows());
  for (Eigen::Index e = 0; e < result.edges.rows(); ++e) {
    const long long a = std::min(result.edges(e, 0), result.edges(e, 1)), b = std::max(result.edges(e, 0), result.edges(e, 1));
    by_pair[a * nv + b] = result.dual_lengths[e];
  }
  Eigen::VectorXd lstar(wt.numEdges());
  for (int e = 0; e < wt.numEdges(); ++e) {
    const auto it = by_pair.find(static_cast<long long>(wt.edges()(e, 0)) * nv + wt.edges()(e, 1));
    if (it == by_pair.end()) throw ff::Error("the result's edges.csv misses an edge of its shell: solve again");
    lstar[e] = it->second;
  }
  return lstar;
}

}  // namespace

ForceDiagram computeForceDiagram(const ff::ResultFolder& result, const std::vector<ff::FreeEdgeFigures>& free_edges) {
  ForceDiagram diagram;
  if (!result.has_solve_data || result.numFaces() == 0) return diagram;
  Eigen::MatrixX3d plan = result.positions;
  plan.col(2).setZero();
  const ff::TriMesh mesh = ff::buildMesh(plan, result.faces);
  const ff::WeightedTriangulation wt(mesh);
  const ff::ForceDiagramSegments segments = ff::forceDiagramSegments(wt, result.weights, free_edges);
  const Eigen::VectorXd lstar = resultDualLengths(result, wt);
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
  diagram.chain = segments.chain;
  diagram.chain_tension.assign(free_edges.size(), 0);
  for (int e = 0; e < E; ++e)
    if (diagram.chain[e] >= 0 && diagram.negative[e]) ++diagram.chain_tension[diagram.chain[e]];
  for (const ff::FreeEdgeFigures& f : free_edges) diagram.dual_points.emplace_back(f.dual_point.x(), f.dual_point.y());
  return diagram;
}

}  // namespace ffgui
