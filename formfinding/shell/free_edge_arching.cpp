#include "formfinding/shell/free_edge_arching.h"

#include <cmath>
#include <string>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/circular_arc.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/weights/free_chains.h"

namespace ff {

ArchedPlan archFreeEdges(const TriMesh& plan, const std::vector<bool>& support, double sag) {
  if (!(sag > 0 && sag < 0.5))
    throw Error("free_edges.sag = " + formatNumber(sag) +
                " must be in (0, 0.5): the rise of each free edge's arc as a fraction of its chord (0.1 is usual)");
  const int nv = static_cast<int>(plan.n_vertices());
  auto xy = [&](int v) { return Eigen::Vector2d(plan.point(TriMesh::VertexHandle(v))[0], plan.point(TriMesh::VertexHandle(v))[1]); };
  Eigen::VectorXd dx = Eigen::VectorXd::Zero(nv), dy = Eigen::VectorXd::Zero(nv);
  std::vector<bool> fixed(nv, false);
  for (auto v : plan.vertices()) fixed[v.idx()] = plan.is_boundary(v) || support[v.idx()];
  ArchedPlan out;
  for (const FreeChain& chain : findFreeChains(plan, support)) {
    if (chain.closed || chain.vertices.front() == chain.vertices.back()) continue;
    const std::vector<int>& c = chain.vertices;
    std::vector<double> along(c.size(), 0.0);
    for (size_t k = 1; k < c.size(); ++k) along[k] = along[k - 1] + (xy(c[k]) - xy(c[k - 1])).norm();
    for (size_t k = 1; k + 1 < c.size(); ++k) {
      const Eigen::Vector2d to = pointOnArc(xy(c.front()), xy(c.back()), sag, along[k] / along.back());
      dx[c[k]] = to.x() - xy(c[k]).x();
      dy[c[k]] = to.y() - xy(c[k]).y();
    }
    ++out.chains;
  }
  if (out.chains == 0)
    throw Error("free_edges.sag is given but the plan has no free edge between two supports: nothing to arch "
                "(leave boundary vertices unsupported, e.g. \"supports\": {\"boundary\": false, \"corners\": true})");
  const WeightedTriangulation wt(plan);
  HeightLifter harmonic(wt.edges(), fixed);
  harmonic.factorize(wt.dualLengths(Eigen::VectorXd::Zero(nv)).cwiseQuotient(wt.edgeLengths()));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nv);
  const Eigen::VectorXd mx = harmonic.solve(zero, dx), my = harmonic.solve(zero, dy);
  out.plan = plan;
  for (auto v : out.plan.vertices()) {
    auto p = out.plan.point(v);
    p[0] += mx[v.idx()];
    p[1] += my[v.idx()];
    out.plan.set_point(v, p);
    out.max_move = std::max(out.max_move, std::hypot(mx[v.idx()], my[v.idx()]));
  }
  for (auto f : out.plan.faces()) {
    Eigen::Vector2d p[3];
    int k = 0;
    for (auto v : out.plan.fv_range(f)) p[k++] = Eigen::Vector2d(out.plan.point(v)[0], out.plan.point(v)[1]);
    const Eigen::Vector2d e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double area = 0.5 * (e1.x() * e2.y() - e1.y() * e2.x());
    if (!(area > 1e-12 * std::max(e1.squaredNorm(), e2.squaredNorm()))) {
      const Eigen::Vector2d c = (p[0] + p[1] + p[2]) / 3;
      throw Error("free_edges.sag = " + formatNumber(sag) + " folds triangle " + std::to_string(f.idx()) + " near (" +
                  formatNumber(c.x(), 4) + ", " + formatNumber(c.y(), 4) +
                  "): use a smaller sag or a finer plan (a plan meshed from an outline is meshed on the arched outline)");
    }
  }
  return out;
}

}  // namespace ff
