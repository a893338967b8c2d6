#include "formfinding/weights/free_chains.h"

#include "formfinding/mesh/boundary_loops.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace ff {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

Eigen::Vector2d xy(const TriMesh& plan, int v) {
  const auto& p = plan.point(TriMesh::VertexHandle(v));
  return {p[0], p[1]};
}

// The polygon of a chain: its vertices in boundary order (a loop with one support lists it once).
std::vector<int> polygonOf(const FreeChain& chain) {
  std::vector<int> poly = chain.vertices;
  if (!chain.closed && poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
  return poly;
}

std::vector<Eigen::Vector2d> centredPoints(const TriMesh& plan, const std::vector<int>& poly, Eigen::Vector2d& centre) {
  centre.setZero();
  for (int v : poly) centre += xy(plan, v);
  centre /= static_cast<double>(poly.size());
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(poly.size());
  for (int v : poly) pts.push_back(xy(plan, v) - centre);
  return pts;
}

// True when two non-adjacent sides of the polygon meet (exact predicates; sweep by smallest x).
bool selfIntersecting(const std::vector<Eigen::Vector2d>& pts) {
  const size_t n = pts.size();
  std::vector<size_t> order(n);
  for (size_t k = 0; k < n; ++k) order[k] = k;
  auto lo = [&](size_t k) { return std::min(pts[k].x(), pts[(k + 1) % n].x()); };
  auto hi = [&](size_t k) { return std::max(pts[k].x(), pts[(k + 1) % n].x()); };
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return lo(a) < lo(b); });
  auto seg = [&](size_t k) {
    return K::Segment_2(K::Point_2(pts[k].x(), pts[k].y()), K::Point_2(pts[(k + 1) % n].x(), pts[(k + 1) % n].y()));
  };
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = a + 1; b < n && lo(order[b]) <= hi(order[a]); ++b) {
      const size_t i = order[a], j = order[b];
      const bool adjacent = (i + 1) % n == j || (j + 1) % n == i;
      if (adjacent) {
        // Adjacent sides share one point; they conflict only if they fold back onto each other.
        const size_t shared = (i + 1) % n == j ? j : i;
        const size_t before = (shared + n - 1) % n, after = (shared + 1) % n;
        const K::Point_2 p(pts[before].x(), pts[before].y()), q(pts[shared].x(), pts[shared].y()),
            r(pts[after].x(), pts[after].y());
        if (n > 3 && CGAL::collinear(p, q, r) && CGAL::collinear_are_ordered_along_line(q, p, r)) return true;
        if (n > 3 && CGAL::collinear(p, q, r) && CGAL::collinear_are_ordered_along_line(q, r, p)) return true;
        continue;
      }
      if (CGAL::do_intersect(seg(i), seg(j))) return true;
    }
  }
  return false;
}

double signedArea(const std::vector<Eigen::Vector2d>& pts) {
  double a = 0;
  for (size_t k = 0; k < pts.size(); ++k) {
    const Eigen::Vector2d& p = pts[k];
    const Eigen::Vector2d& q = pts[(k + 1) % pts.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// The chain's columns: w_i = |x~_i|^2 + a_i . theta with a_i = (-2 x~_i, -2 y~_i, 1) in coordinates
// centred on the chain, theta = (p~_c, q~_c) restricted to the supports' w = 0 (theta0 + N tau).
// theta0 makes the chain's weights smallest (least squares: exactly 0 where the chain lies on a
// circle through its supports); each column is scaled to entries of at most 1.
// p_c = centre + theta.head(2) follows with the same scaling: point_offset, point_basis (2 x columns).
void chainColumns(const TriMesh& plan, const std::vector<bool>& support, const FreeChain& chain,
                  Eigen::VectorXd& offset, std::vector<Eigen::Triplet<double>>& entries, Eigen::Vector2d& point_offset,
                  Eigen::Matrix2Xd& point_basis) {
  Eigen::Vector2d centre;
  const std::vector<int> poly = polygonOf(chain);
  const std::vector<Eigen::Vector2d> pts = centredPoints(plan, poly, centre);
  std::vector<int> supports, frees;
  for (size_t k = 0; k < poly.size(); ++k) (support[poly[k]] ? supports : frees).push_back(static_cast<int>(k));
  auto row = [&](int k) { return Eigen::RowVector3d(-2 * pts[k].x(), -2 * pts[k].y(), 1.0); };
  Eigen::MatrixXd A(supports.size(), 3);
  Eigen::VectorXd b(supports.size());
  for (size_t r = 0; r < supports.size(); ++r) {
    A.row(r) = row(supports[r]);
    b[r] = -pts[supports[r]].squaredNorm();
  }
  Eigen::Vector3d theta_p = Eigen::Vector3d::Zero();
  Eigen::MatrixXd N = Eigen::Matrix3d::Identity();
  if (!supports.empty()) {
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    theta_p = svd.solve(b);
    N = svd.matrixV().rightCols(3 - static_cast<int>(supports.size()));
  }
  Eigen::MatrixXd M(frees.size(), 3);
  Eigen::VectorXd r(frees.size());
  for (size_t k = 0; k < frees.size(); ++k) {
    M.row(k) = row(frees[k]);
    r[k] = pts[frees[k]].squaredNorm() + M.row(k).dot(theta_p);
  }
  const Eigen::MatrixXd MN = M * N;
  const Eigen::VectorXd tau = MN.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(-r);
  const Eigen::Vector3d theta0 = theta_p + N * tau;
  point_offset = centre + theta0.head<2>();
  point_basis.resize(2, MN.cols());
  for (int c = 0; c < MN.cols(); ++c) {
    const double scale = MN.col(c).cwiseAbs().maxCoeff();
    point_basis.col(c) = N.col(c).head<2>() / scale;
    for (size_t k = 0; k < frees.size(); ++k) {
      const int v = poly[frees[k]];
      if (c == 0) offset[v] = pts[frees[k]].squaredNorm() + M.row(k).dot(theta0);
      if (MN(k, c) != 0) entries.emplace_back(v, chain.first_column + c, MN(k, c) / scale);
    }
  }
}

}  // namespace

const char* toString(ChainShape s) {
  switch (s) {
    case ChainShape::Inward: return "inward";
    case ChainShape::Straight: return "straight";
    case ChainShape::Outward: return "outward";
    case ChainShape::Crossing: return "crossing";
  }
  return "?";
}

std::vector<FreeChain> findFreeChains(const TriMesh& plan, const std::vector<bool>& support) {
  if (support.size() != plan.n_vertices())
    throw Error("free chains: " + std::to_string(support.size()) + " support flags for " +
                std::to_string(plan.n_vertices()) + " vertices");
  std::vector<FreeChain> chains;
  for (std::vector<int> loop : boundaryLoops(plan)) {
    const auto first_support = std::find_if(loop.begin(), loop.end(), [&](int v) { return support[v]; });
    if (first_support == loop.end()) {
      FreeChain c;
      c.vertices = loop;
      c.closed = true;
      chains.push_back(std::move(c));
      continue;
    }
    std::rotate(loop.begin(), first_support, loop.end());
    loop.push_back(loop.front());  // walk back to the first support
    FreeChain c;
    for (int v : loop) {
      c.vertices.push_back(v);
      if (!support[v] || c.vertices.size() == 1) continue;
      if (c.vertices.size() > 2) chains.push_back(c);
      c.vertices.assign(1, v);
    }
  }
  return chains;
}

ChainShape chainShape(const TriMesh& plan, const FreeChain& chain) {
  Eigen::Vector2d centre;
  const std::vector<int> poly = polygonOf(chain);
  const std::vector<Eigen::Vector2d> pts = centredPoints(plan, poly, centre);
  double length = 0;
  for (size_t k = 0; k + 1 < chain.vertices.size(); ++k)
    length += (xy(plan, chain.vertices[k + 1]) - xy(plan, chain.vertices[k])).norm();
  if (chain.closed) length += (xy(plan, chain.vertices.front()) - xy(plan, chain.vertices.back())).norm();
  const double area = signedArea(pts);
  if (!(std::abs(area) > 1e-9 * length * length)) return ChainShape::Straight;
  if (selfIntersecting(pts)) return ChainShape::Crossing;
  return area > 0 ? ChainShape::Inward : ChainShape::Outward;
}

std::string describeChainProblem(const TriMesh& plan, const FreeChain& chain, ChainShape shape) {
  const std::string which =
      chain.closed ? "the free boundary loop through vertex " + std::to_string(chain.vertices.front()) + " (" +
                         std::to_string(chain.freeVertices()) + " free vertices, no support)"
      : chain.vertices.front() == chain.vertices.back()
          ? "the free chain from support " + std::to_string(chain.vertices.front()) + " around to itself (" +
                std::to_string(chain.freeVertices()) + " free vertices)"
          : "the free chain between supports " + std::to_string(chain.vertices.front()) + " and " +
                std::to_string(chain.vertices.back()) + " (" + std::to_string(chain.freeVertices()) + " free vertices)";
  switch (shape) {
    case ChainShape::Straight:
      return which + " is straight in plan: the duals of its edges are parallel and meet only at infinity, so it "
                     "cannot carry itself; curve it inward (\"free_edges\": {\"sag\": 0.1}) or support it";
    case ChainShape::Outward:
      return which + " bulges outward: it can be closed only with tension along it; curve it inward "
                     "(\"free_edges\": {\"sag\": 0.1}) or support it";
    case ChainShape::Crossing:
      return which + " crosses its own chord: no dual point closes it; make the free edge one inward arc or support it";
    case ChainShape::Inward:
      break;
  }
  return which + " can be closed";
}

Eigen::Vector2d ChainClosure::dualPoint(int c, const Eigen::VectorXd& u) const {
  const FreeChain& chain = chains.at(static_cast<size_t>(c));
  return point_offset[c] + point_basis[c] * u.segment(chain.first_column, chain.columns);
}

Eigen::VectorXd ChainClosure::consistentWeights(const TriMesh& plan, const Eigen::VectorXd& w,
                                                const Eigen::VectorXd& u) const {
  if (w.size() != space.numVertices() || u.size() != space.numUnknowns())
    throw Error("free chains: " + std::to_string(w.size()) + " weights and " + std::to_string(u.size()) +
                " coordinates for a closure of " + std::to_string(space.numVertices()) + " vertices and " +
                std::to_string(space.numUnknowns()) + " unknowns");
  Eigen::VectorXd out = w;
  for (size_t c = 0; c < chains.size(); ++c) {
    const FreeChain& chain = chains[c];
    if (chain.closed) continue;
    const Eigen::Vector2d p = dualPoint(static_cast<int>(c), u);
    const size_t n = chain.vertices.size();
    std::vector<double> walked(n), arc(n, 0.0);
    walked[0] = w[chain.vertices[0]];
    for (size_t k = 1; k < n; ++k) {
      const Eigen::Vector2d a = xy(plan, chain.vertices[k - 1]), b = xy(plan, chain.vertices[k]);
      walked[k] = walked[k - 1] + (b - a).dot(b + a - 2 * p);
      arc[k] = arc[k - 1] + (b - a).norm();
    }
    const double mismatch = walked[n - 1] - w[chain.vertices[n - 1]];
    for (size_t k = 1; k + 1 < n; ++k) out[chain.vertices[k]] = walked[k] - mismatch * (arc[k] / arc[n - 1]);
  }
  return out;
}

ChainClosure closeFreeChains(const TriMesh& plan, const std::vector<bool>& support, bool close_outward) {
  ChainClosure out;
  out.chains = findFreeChains(plan, support);
  const int nv = static_cast<int>(plan.n_vertices()), ne = static_cast<int>(plan.n_edges());
  for (size_t c = 0; c < out.chains.size(); ++c) {
    const ChainShape shape = chainShape(plan, out.chains[c]);
    if (shape != ChainShape::Inward && !(close_outward && shape == ChainShape::Outward))
      throw ChainError(describeChainProblem(plan, out.chains[c], shape), shape, static_cast<int>(c));
  }
  std::vector<bool> in_chain(nv, false);
  for (const auto& c : out.chains)
    for (int v : c.vertices) in_chain[v] = true;
  // Columns: free interior vertices in vertex order, then each chain's parameters.
  out.space.offset = Eigen::VectorXd::Zero(nv);
  std::vector<Eigen::Triplet<double>> entries;
  int column = 0;
  for (int v = 0; v < nv; ++v)
    if (!support[v] && !in_chain[v]) entries.emplace_back(v, column++, 1.0);
  out.point_offset.resize(out.chains.size());
  out.point_basis.resize(out.chains.size());
  for (size_t c = 0; c < out.chains.size(); ++c) {
    FreeChain& chain = out.chains[c];
    const int supports = chain.closed ? 0 : (chain.vertices.front() == chain.vertices.back() ? 1 : 2);
    chain.first_column = column;
    chain.columns = 3 - supports;
    column += chain.columns;
    chainColumns(plan, support, chain, out.space.offset, entries, out.point_offset[c], out.point_basis[c]);
  }
  out.space.basis.resize(nv, column);
  out.space.basis.setFromTriplets(entries.begin(), entries.end());
  // The ghost term of each chain edge a -> b (boundary order, the plan on its right): the signed
  // distance from p_c to its line, positive on the left (outside the plan).
  out.ghost_offset = Eigen::VectorXd::Zero(ne);
  out.chain_edge.assign(ne, false);
  std::vector<Eigen::Triplet<double>> ghost;
  for (size_t c = 0; c < out.chains.size(); ++c) {
    const FreeChain& chain = out.chains[c];
    const size_t n = chain.vertices.size(), sides = chain.closed ? n : n - 1;
    for (size_t k = 0; k < sides; ++k) {
      const int a = chain.vertices[k], b = chain.vertices[(k + 1) % n];
      const auto h = plan.find_halfedge(TriMesh::VertexHandle(a), TriMesh::VertexHandle(b));
      const int e = plan.edge_handle(h).idx();
      const Eigen::Vector2d d = (xy(plan, b) - xy(plan, a)).normalized(), outside(-d.y(), d.x());
      out.chain_edge[e] = true;
      out.ghost_offset[e] = (out.point_offset[c] - xy(plan, a)).dot(outside);
      for (int j = 0; j < chain.columns; ++j)
        ghost.emplace_back(e, chain.first_column + j, out.point_basis[c].col(j).dot(outside));
    }
  }
  out.ghost_jacobian.resize(ne, column);
  out.ghost_jacobian.setFromTriplets(ghost.begin(), ghost.end());
  return out;
}

}  // namespace ff
