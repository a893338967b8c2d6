#include "formfinding/io/result_force_diagram.h"

#include <algorithm>
#include <unordered_map>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/force_diagram.h"
#include "formfinding/weights/tension_rule.h"

namespace ff {

ResultForceDiagram resultForceDiagram(const ResultFolder& result) {
  if (!result.has_solve_data)
    throw Error(result.dir + " is a packing folder without weights: its force diagram is in the solve's folder");
  Eigen::MatrixX3d xy = result.positions;
  xy.col(2).setZero();
  const TriMesh plan = buildMesh(xy, result.faces);
  const WeightedTriangulation wt(plan);
  ResultForceDiagram out;
  out.free_edges = chainDualPoints(plan, result.support, result.weights);
  const ForceDiagramSegments segments = forceDiagramSegments(wt, result.weights, out.free_edges);
  const long long nv = wt.numVertices();
  std::unordered_map<long long, int> wt_edge;
  wt_edge.reserve(2 * wt.numEdges());
  for (int e = 0; e < wt.numEdges(); ++e) wt_edge[static_cast<long long>(wt.edges()(e, 0)) * nv + wt.edges()(e, 1)] = e;
  const Eigen::Index E = result.edges.rows();
  out.from.resize(E, 2);
  out.to.resize(E, 2);
  out.dual_lengths = result.dual_lengths;
  out.chain.assign(E, -1);
  out.tension.assign(E, false);
  const double allowance = tensionAllowance(wt.numEdges() > 0 ? wt.edgeLengths().mean() : 1.0);
  for (Eigen::Index e = 0; e < E; ++e) {
    const int i = result.edges(e, 0), j = result.edges(e, 1);
    const auto it = wt_edge.find(static_cast<long long>(std::min(i, j)) * nv + std::max(i, j));
    if (it == wt_edge.end()) throw Error(result.dir + ": edges.csv names an edge the shell does not have: solve again");
    out.from.row(e) = segments.from.row(it->second);
    out.to.row(e) = segments.to.row(it->second);
    out.chain[e] = segments.chain[it->second];
    out.tension[e] = isTensionEdge(result.dual_lengths[e], !result.support[i] || !result.support[j], allowance);
    out.tension_count += out.tension[e];
  }
  return out;
}

}  // namespace ff
