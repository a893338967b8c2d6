#include "formfinding/shell/force_diagram.h"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "formfinding/base/error.h"
#include "formfinding/weights/free_chains.h"

namespace ff {

ForceDiagramSegments forceDiagramSegments(const WeightedTriangulation& wt, const Eigen::VectorXd& weights,
                                          const std::vector<FreeEdgeFigures>& free_edges) {
  const long long nv = wt.numVertices();
  if (weights.size() != nv)
    throw Error("force diagram: " + std::to_string(weights.size()) + " weights for " + std::to_string(nv) + " vertices");
  const WeightedTriangulation::DualSegments dual = wt.dualSegments(weights);
  ForceDiagramSegments out;
  out.from = dual.from.leftCols<2>();
  out.to = dual.to.leftCols<2>();
  out.chain.assign(wt.numEdges(), -1);
  std::unordered_map<long long, int> edge_of;
  edge_of.reserve(2 * wt.numEdges());
  for (int e = 0; e < wt.numEdges(); ++e) {
    const long long a = std::min(wt.edges()(e, 0), wt.edges()(e, 1)), b = std::max(wt.edges()(e, 0), wt.edges()(e, 1));
    edge_of[a * nv + b] = e;
  }
  for (size_t c = 0; c < free_edges.size(); ++c) {
    const std::vector<int>& v = free_edges[c].vertices;
    const size_t n = v.size(), sides = free_edges[c].closed ? n : (n > 0 ? n - 1 : 0);
    for (size_t k = 0; k < sides; ++k) {
      const long long a = std::min(v[k], v[(k + 1) % n]), b = std::max(v[k], v[(k + 1) % n]);
      const auto it = edge_of.find(a * nv + b);
      if (it == edge_of.end())
        throw Error("force diagram: free chain " + std::to_string(c) + " names vertices " + std::to_string(a) + " and " +
                    std::to_string(b) + ", which are not joined by an edge");
      out.to.row(it->second) = free_edges[c].dual_point.transpose();
      out.chain[it->second] = static_cast<int>(c);
    }
  }
  return out;
}

std::vector<FreeEdgeFigures> chainDualPoints(const TriMesh& plan, const std::vector<bool>& support,
                                             const Eigen::VectorXd& weights) {
  if (weights.size() != static_cast<Eigen::Index>(plan.n_vertices()))
    throw Error("force diagram: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(plan.n_vertices()) + " vertices");
  const ChainClosure closure = closeFreeChains(plan, support, /*close_outward=*/true);
  std::vector<FreeEdgeFigures> out;
  if (!closure.hasChains()) return out;
  const Eigen::VectorXd u = closure.space.coordinates(weights);
  for (size_t c = 0; c < closure.chains.size(); ++c) {
    FreeEdgeFigures f;
    f.vertices = closure.chains[c].vertices;
    f.closed = closure.chains[c].closed;
    f.dual_point = closure.dualPoint(static_cast<int>(c), u);
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace ff
