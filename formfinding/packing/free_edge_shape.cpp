#include "formfinding/packing/free_edge_shape.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

#include <Eigen/LU>

#include "formfinding/base/error.h"

namespace ff {

namespace {

Eigen::Vector2d planOf(const Eigen::MatrixX3d& X, int v) { return {X(v, 0), X(v, 1)}; }

long long edgeKey(int a, int b) { return static_cast<long long>(std::min(a, b)) << 32 | std::max(a, b); }

// For every chain edge, the third vertex of its face.
std::unordered_map<long long, int> chainEdgeFaces(const std::vector<FreeEdgeChain>& chains, const Eigen::MatrixX3i& F) {
  std::unordered_map<long long, int> third;
  for (const FreeEdgeChain& chain : chains) {
    const std::vector<int>& c = chain.vertices;
    for (size_t i = 0; i + 1 < c.size() + (chain.closed ? 1 : 0); ++i) third[edgeKey(c[i], c[(i + 1) % c.size()])] = -1;
  }
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto it = third.find(edgeKey(F(f, k), F(f, (k + 1) % 3)));
      if (it != third.end()) it->second = F(f, (k + 2) % 3);
    }
  return third;
}

}  // namespace

// The circle (Kasa's algebraic least-squares fit) through `points`, signed by the outward direction
// at `at`; the line through `at` with normal `outward` where they are collinear (radius beyond
// 1e4 x `length`).
FreeEdgeShape::Local FreeEdgeShape::fittedEdge(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& outward,
                                               const Eigen::Vector2d& at, double length) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& q : points) mean += q;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const auto& q : points) {  // x^2 + y^2 + D x + E y + F = 0 about the mean
    const Eigen::Vector2d d = q - mean;
    const Eigen::Vector3d row(d.x(), d.y(), 1.0);
    A += row * row.transpose();
    b -= row * d.squaredNorm();
  }
  Local L;
  L.normal = outward.norm() > 0 ? Eigen::Vector2d(outward.normalized()) : Eigen::Vector2d::Zero();
  L.centre = at;
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(A);
  if (!lu.isInvertible()) return L;
  const Eigen::Vector3d def = lu.solve(b);
  const Eigen::Vector2d centre = mean - def.head<2>() / 2;
  const double r2 = def.head<2>().squaredNorm() / 4 - def[2];
  if (!(r2 > 0) || !(std::sqrt(r2) < 1e4 * length)) return L;
  return withSign(Local{centre, L.normal, std::sqrt(r2), 1.0}, outward, at);
}

// L with its sign for the outward direction at `at` (a line: its normal there).
FreeEdgeShape::Local FreeEdgeShape::withSign(Local L, const Eigen::Vector2d& outward, const Eigen::Vector2d& at) {
  L.normal = outward.norm() > 0 ? Eigen::Vector2d(outward.normalized()) : Eigen::Vector2d::Zero();
  if (L.radius == 0) L.centre = at;
  else L.sign = (at - L.centre).dot(L.normal) >= 0 ? 1.0 : -1.0;
  return L;
}

double FreeEdgeShape::maxDeviation(const Local& L, const std::vector<Eigen::Vector2d>& points) {
  double worst = 0;
  for (const auto& q : points)
    worst = std::max(worst, L.radius > 0 ? std::abs((q - L.centre).norm() - L.radius) : INFINITY);
  return worst;
}

// Per chain vertex, the edge near it as it was: the one circle through the whole chain when every
// vertex is within kCircular h of it, else the circle fitted to the vertex and two neighbours on
// each side.
std::vector<FreeEdgeShape::Local> FreeEdgeShape::edgeAsItWas(const std::vector<Eigen::Vector2d>& p,
                                                             const std::vector<Eigen::Vector2d>& outward, bool closed,
                                                             double length, double h) {
  const int n = static_cast<int>(p.size());
  std::vector<Local> local(n);
  const Local whole = fittedEdge(p, outward[n / 2], p[n / 2], length);
  if (maxDeviation(whole, p) <= kCircular * h) {
    for (int i = 0; i < n; ++i) local[i] = withSign(whole, outward[i], p[i]);
    return local;
  }
  std::vector<Eigen::Vector2d> near;
  for (int i = 0; i < n; ++i) {
    near.clear();
    for (int d = -2; d <= 2; ++d) {
      const int j = closed ? (i + d + n) % n : i + d;
      if (j >= 0 && j < n) near.push_back(p[j]);
    }
    local[i] = fittedEdge(near, outward[i], p[i], length);
  }
  return local;
}

FreeEdgeShape::FreeEdgeShape(const std::vector<FreeEdgeChain>& chains, const Eigen::MatrixX3d& X,
                             const Eigen::MatrixX3i& faces, const std::vector<VertexFreedom>& freedom, double h)
    : member_(X.rows()), h_(h) {
  const int nv = static_cast<int>(X.rows());
  for (const FreeEdgeChain& chain : chains) {
    if (chain.vertices.size() < 3)
      throw Error("a free edge needs at least 3 vertices, not " + std::to_string(chain.vertices.size()));
    for (int v : chain.vertices)
      if (v < 0 || v >= nv)
        throw Error("free-edge vertex id " + std::to_string(v) + " is out of range (the mesh has " +
                    std::to_string(nv) + " vertices, ids from 0)");
  }
  const std::unordered_map<long long, int> third = chainEdgeFaces(chains, faces);
  for (size_t ci = 0; ci < chains.size(); ++ci) {
    const std::vector<int>& c = chains[ci].vertices;
    const bool closed = chains[ci].closed;
    const int n = static_cast<int>(c.size());
    std::vector<Eigen::Vector2d> p(n), outward(n, Eigen::Vector2d::Zero());
    for (int i = 0; i < n; ++i) p[i] = planOf(X, c[i]);
    for (int i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {  // edge i -> i + 1: outward, away from its face
      const int j = (i + 1) % n;
      const Eigen::Vector2d d = p[j] - p[i];
      Eigen::Vector2d m(d.y(), -d.x());
      const int t = third.at(edgeKey(c[i], c[j]));
      if (t >= 0 && m.dot(planOf(X, t) - p[i]) > 0) m = -m;
      if (m.norm() > 0) m.normalize();
      outward[i] += m;
      outward[j] += m;
    }
    std::vector<double> arc(n, 0.0);  // arc length along the chain
    for (int i = 1; i < n; ++i) arc[i] = arc[i - 1] + (p[i] - p[i - 1]).norm();
    local_.push_back(edgeAsItWas(p, outward, closed, arc.back(), h));
    closed_.push_back(closed);
    at_.push_back(p);
    arc_.push_back(std::move(arc));
    for (int i = 0; i < n; ++i) member_[c[i]] = {static_cast<int>(ci), i};
    const int n_pairs = closed ? n : n - 1;
    for (int i = 0; i < n_pairs; ++i) {
      const int v = c[i], w = c[(i + 1) % n];
      if (freedom[v] != VertexFreedom::Fixed && freedom[w] != VertexFreedom::Fixed) pairs_.push_back({v, w});
    }
    for (int v : c)
      if (freedom[v] != VertexFreedom::Fixed) anchors_.push_back(v);
  }
}

FreeEdgeShape::Place FreeEdgeShape::place(const Eigen::MatrixX3d& X, int v) const {
  constexpr int kWindow = 3;  // a vertex slides by less than this many edges
  const Member& m = member_[v];
  const std::vector<Eigen::Vector2d>& at = at_[m.chain];
  const int n = static_cast<int>(at.size());
  const bool closed = closed_[m.chain];
  const Eigen::Vector2d p = planOf(X, v);
  int best = m.index;
  for (int d = -kWindow; d <= kWindow; ++d) {
    int j = m.index + d;
    if (closed) j = ((j % n) + n) % n;
    if (j < 0 || j >= n) continue;
    if ((at[j] - p).squaredNorm() < (at[best] - p).squaredNorm()) best = j;
  }
  Place out;
  const Local& L = local_[m.chain][best];
  if (L.radius == 0) {
    out.grad_o = Eigen::Vector3d(L.normal.x(), L.normal.y(), 0);
    out.o = (p - L.centre).dot(L.normal);
  } else {
    const Eigen::Vector2d r = p - L.centre;
    const double rn = r.norm();
    out.grad_o = rn > 0 ? Eigen::Vector3d(L.sign * r.x() / rn, L.sign * r.y() / rn, 0) : Eigen::Vector3d::Zero();
    out.o = L.sign * (rn - L.radius);
  }
  if (closed) return out;  // phi = 1
  // t: the arc-length fraction of p's foot on the chain as it was (segments best-1..best+1).
  const std::vector<double>& arc = arc_[m.chain];
  double best_d2 = INFINITY;
  for (int a = std::max(best - 1, 0); a <= std::min(best, n - 2); ++a) {
    const Eigen::Vector2d seg = at[a + 1] - at[a];
    const double len2 = seg.squaredNorm();
    if (!(len2 > 0)) continue;
    const double tau = std::clamp((p - at[a]).dot(seg) / len2, 0.0, 1.0);
    const double d2 = (at[a] + tau * seg - p).squaredNorm();
    if (d2 >= best_d2) continue;
    best_d2 = d2;
    const double length = arc.back(), t = (arc[a] + tau * (arc[a + 1] - arc[a])) / length;
    out.phi = 4 * t * (1 - t);
    const Eigen::Vector2d dt = tau > 0 && tau < 1 ? Eigen::Vector2d(seg / (std::sqrt(len2) * length)) : Eigen::Vector2d::Zero();
    out.grad_phi = 4 * (1 - 2 * t) * Eigen::Vector3d(dt.x(), dt.y(), 0);
  }
  return out;
}

int FreeEdgeShape::rowVertices(int k, int* v) const {
  if (k < static_cast<int>(pairs_.size())) {
    v[0] = pairs_[k][0];
    v[1] = pairs_[k][1];
    return 2;
  }
  v[0] = anchors_[k - pairs_.size()];
  return 1;
}

void FreeEdgeShape::row(int k, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
                        const std::vector<VertexFreedom>& freedom, const std::vector<int>& coordinate,
                        ResidualBlock& out) const {
  int vs[2];
  const int n = rowVertices(k, vs);
  std::pair<int, Eigen::Vector3d> grads[2];
  if (n == 1) {  // anchor: a o_v / h; a tangential coordinate moves its vertex by h t_a
    const Place a = place(X, vs[0]);
    out.r = Eigen::Vector3d(anchor_ * a.o / h_, 0, 0);
    grads[0] = {vs[0], anchor_ * a.grad_o};
  } else {
    const Place a = place(X, vs[0]), b = place(X, vs[1]);
    out.r = Eigen::Vector3d((a.o * b.phi - b.o * a.phi) / h_, 0, 0);
    // d/dx_v = (phi_w grad o_v - o_w grad phi_v) / h, d/dx_w = (o_v grad phi_w - phi_v grad o_w) / h.
    grads[0] = {vs[0], b.phi * a.grad_o - b.o * a.grad_phi};
    grads[1] = {vs[1], a.o * b.grad_phi - a.phi * b.grad_o};
  }
  int nl = 0;
  for (int i = 0; i < n; ++i) {
    const auto& [x, g] = grads[i];
    if (freedom[x] == VertexFreedom::Fixed) continue;
    out.J(0, nl) = g.dot(T1.row(x).transpose());
    out.idx[nl++] = coordinate[x];
    if (freedom[x] == VertexFreedom::Surface) {
      out.J(0, nl) = g.dot(T2.row(x).transpose());
      out.idx[nl++] = coordinate[x] + 1;
    }
  }
  out.rows = 1;
  out.unknowns = nl;
  out.value = out.r[0] * out.r[0];
}

double FreeEdgeShape::maxResidual(const Eigen::MatrixX3d& X) const {
  double worst = 0;
  for (const auto& [v, w] : pairs_) {
    const Place a = place(X, v), b = place(X, w);
    worst = std::max(worst, std::abs(a.o * b.phi - b.o * a.phi) / h_);
  }
  return worst;
}

double FreeEdgeShape::maxOffset(const Eigen::MatrixX3d& X) const {
  double worst = 0;
  for (const auto& pair : pairs_)
    for (int v : pair) worst = std::max(worst, std::abs(place(X, v).o));
  return worst;
}

}  // namespace ff
