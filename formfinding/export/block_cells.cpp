#include "formfinding/export/block_cells.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/packing/tangency.h"

namespace ff {

const char* toString(BlockCells cells) { return cells == BlockCells::Dual ? "dual" : "packing"; }

namespace {

using Vec2 = Eigen::Vector2d;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

double loopArea2(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t k = 0; k < p.size(); ++k) a += cross2(p[k], p[(k + 1) % p.size()]);
  return 0.5 * a;
}

std::uint64_t pairKey(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

// The plan geometry the clipping reads: positions, power lines and the dual vertices c_ijk of the
// weighted triangulation, plus adjacency. Power line e < #E is edge e's, through its power point
// (edge splits d_ij); beyond, lines between vertices that share no edge, made when a cell meets a
// vertex it is not joined to (only where the triangulation is not regular, as between two
// supports), with the same d = (l^2 + w_lo - w_hi) / (2 l).
struct PowerPlan {
  const WeightedTriangulation& wt;
  const Eigen::VectorXd& w;
  std::vector<Vec2> x;                        // #V plan positions
  std::vector<std::array<int, 2>> ends;       // each line's vertices, lower first
  std::vector<double> split;                  // each line's d (from its lower vertex)
  Eigen::MatrixX3d dual;                      // #F dual vertices
  std::vector<std::vector<int>> vertex_edges;  // edges at each vertex
  std::vector<std::vector<int>> vertex_faces;  // faces at each vertex
  std::vector<std::array<int, 2>> edge_faces;  // faces of each edge (second -1 on the boundary)
  std::unordered_map<std::uint64_t, int> line_of;

  PowerPlan(const WeightedTriangulation& t, const Eigen::VectorXd& weights) : wt(t), w(weights), dual(t.dualVertices(weights)) {
    const int nv = t.numVertices(), ne = t.numEdges(), nf = t.numFaces();
    x.resize(static_cast<size_t>(nv));
    for (int i = 0; i < nv; ++i) x[i] = t.positions().row(i).head<2>().transpose();
    const Eigen::VectorXd d = t.edgeSplits(weights);
    vertex_edges.resize(static_cast<size_t>(nv));
    for (int e = 0; e < ne; ++e) {
      ends.push_back({t.edges()(e, 0), t.edges()(e, 1)});
      split.push_back(d[e]);
      line_of.emplace(pairKey(t.edges()(e, 0), t.edges()(e, 1)), e);
      for (int k = 0; k < 2; ++k) vertex_edges[t.edges()(e, k)].push_back(e);
    }
    vertex_faces.resize(static_cast<size_t>(nv));
    edge_faces.assign(static_cast<size_t>(ne), {-1, -1});
    for (int f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        vertex_faces[t.faces()(f, k)].push_back(f);
        auto& ef = edge_faces[t.faceEdges()(f, k)];
        (ef[0] < 0 ? ef[0] : ef[1]) = f;
      }
  }
  int line(int a, int b) {
    const int l = std::min(a, b), h = std::max(a, b);
    auto it = line_of.find(pairKey(l, h));
    if (it != line_of.end()) return it->second;
    const double len = (x[h] - x[l]).norm();
    ends.push_back({l, h});
    split.push_back((len * len + w[l] - w[h]) / (2 * len));
    line_of.emplace(pairKey(l, h), static_cast<int>(ends.size()) - 1);
    return static_cast<int>(ends.size()) - 1;
  }
  bool isEdge(int e) const { return e < wt.numEdges(); }
  int lo(int e) const { return ends[e][0]; }
  int hi(int e) const { return ends[e][1]; }
  Vec2 direction(int e) const { return x[hi(e)] - x[lo(e)]; }
  double length(int e) const { return isEdge(e) ? wt.edgeLengths()[e] : direction(e).norm(); }
  Vec2 powerPoint(int e) const { return x[lo(e)] + (split[e] / length(e)) * direction(e); }
  // Signed distance (times l_e) of p from the power line of e, positive towards hi(e).
  double side(int e, const Vec2& p) const { return (p - powerPoint(e)).dot(direction(e)); }
};

// A point of the subdivision before merging: a mesh vertex, where a power line crosses a mesh
// edge, or where two power lines meet (a dual vertex).
enum class RawKind { Corner = 0, EdgeCross = 1, PowerVertex = 2 };
struct RawPoint {
  Vec2 p;
  RawKind kind;
  int face;       // a face holding it
  int edge = -1;  // EdgeCross: the mesh edge
  double t = 0;   // EdgeCross: parameter from the edge's lower vertex
};

// A vertex of a polygon being clipped and the side leaving it: a mesh edge (on_mesh_edge) or a
// power line (the edge whose power line it is).
struct ClipVertex {
  int raw;
  bool on_mesh_edge;
  int side;
};

class DualClipper {
 public:
  explicit DualClipper(PowerPlan& plan) : plan_(plan) {
    for (size_t i = 0; i < plan.x.size(); ++i) raw_.push_back({plan.x[i], RawKind::Corner, -1});
  }
  const std::vector<RawPoint>& raw() const { return raw_; }

  // The piece of cell i in face f: the triangle clipped by the power lines of i's edges, and by
  // those between i and the other vertices of f and of its neighbouring faces.
  std::vector<ClipVertex> piece(int i, int f) {
    const auto& F = plan_.wt.faces();
    std::vector<ClipVertex> poly;
    for (int c = 0; c < 3; ++c) {
      if (raw_[F(f, c)].face < 0) raw_[F(f, c)].face = f;
      poly.push_back({F(f, c), true, plan_.wt.faceEdges()(f, (c + 2) % 3)});
    }
    std::vector<int> lines = plan_.vertex_edges[i];
    auto compete = [&](int k) {
      if (k == i) return;
      const int e = plan_.line(i, k);
      if (std::find(lines.begin(), lines.end(), e) == lines.end()) lines.push_back(e);
    };
    for (int c = 0; c < 3; ++c) {
      compete(F(f, c));
      for (int g : plan_.edge_faces[plan_.wt.faceEdges()(f, c)])
        if (g >= 0)
          for (int k = 0; k < 3; ++k) compete(F(g, k));
    }
    for (int e : lines) {
      poly = clip(poly, e, i == plan_.lo(e) ? 1.0 : -1.0, f);
      if (poly.size() < 3) return {};
    }
    return poly;
  }
  Vec2 at(int raw) const { return raw_[raw].p; }

 private:
  // Keeps sigma * side(e, p) <= 0 (Sutherland-Hodgman, one half-plane).
  std::vector<ClipVertex> clip(const std::vector<ClipVertex>& poly, int e, double sigma, int f) {
    std::vector<ClipVertex> out;
    const size_t n = poly.size();
    for (size_t k = 0; k < n; ++k) {
      const ClipVertex& P = poly[k];
      const ClipVertex& Q = poly[(k + 1) % n];
      const double sp = sigma * plan_.side(e, raw_[P.raw].p), sq = sigma * plan_.side(e, raw_[Q.raw].p);
      if (sp <= 0) out.push_back(P);
      if (sp <= 0 && sq > 0) {
        if (sp == 0) out.back() = {P.raw, false, e};
        else out.push_back({crossing(P, e, f), false, e});
      } else if (sp > 0 && sq < 0) {
        out.push_back({crossing(P, e, f), P.on_mesh_edge, P.side});
      }
    }
    return out;
  }
  // The point where the side leaving P meets the power line of e, computed once per pair.
  int crossing(const ClipVertex& P, int e, int f) {
    const std::uint64_t key = P.on_mesh_edge ? pairKey(P.side, e) : pairKey(std::min(P.side, e), std::max(P.side, e));
    auto& cache = P.on_mesh_edge ? edge_cross_ : power_vertex_;
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    RawPoint r = P.on_mesh_edge ? edgeCross(P.side, e) : powerVertex(P.side, e);
    r.face = r.face < 0 ? f : r.face;
    raw_.push_back(r);
    cache.emplace(key, static_cast<int>(raw_.size()) - 1);
    return static_cast<int>(raw_.size()) - 1;
  }
  RawPoint edgeCross(int mesh_edge, int e) const {
    const Vec2 a = plan_.x[plan_.lo(mesh_edge)], b = plan_.x[plan_.hi(mesh_edge)];
    const double sa = plan_.side(e, a), sb = plan_.side(e, b);
    const double t = std::clamp(sa / (sa - sb), 0.0, 1.0);
    RawPoint r{a + t * (b - a), RawKind::EdgeCross, plan_.edge_faces[mesh_edge][0]};
    r.edge = mesh_edge;
    r.t = t;
    return r;
  }
  // Two power lines of one cell meet at the dual vertex of the face they share; otherwise (a
  // degenerate contact) at the intersection of the lines. Either lies in the face being clipped,
  // which crossing() records (a dual vertex may lie outside its own face).
  RawPoint powerVertex(int e1, int e2) const {
    for (int g : plan_.isEdge(e1) ? plan_.edge_faces[e1] : std::array<int, 2>{-1, -1}) {
      if (g < 0) continue;
      const auto fe = plan_.wt.faceEdges().row(g);
      if (fe[0] == e2 || fe[1] == e2 || fe[2] == e2) return {plan_.dual.row(g).head<2>().transpose(), RawKind::PowerVertex, -1};
    }
    const Vec2 u1 = plan_.direction(e1), u2 = plan_.direction(e2);
    const double r1 = plan_.powerPoint(e1).dot(u1), r2 = plan_.powerPoint(e2).dot(u2);
    const double det = cross2(u1, u2);
    const Vec2 p = std::abs(det) > 0 ? Vec2((r1 * u2.y() - r2 * u1.y()) / det, (u1.x() * r2 - u2.x() * r1) / det)
                                     : 0.5 * (plan_.powerPoint(e1) + plan_.powerPoint(e2));
    return {p, RawKind::PowerVertex, -1};
  }

  PowerPlan& plan_;
  std::vector<RawPoint> raw_;
  std::unordered_map<std::uint64_t, int> edge_cross_, power_vertex_;
};

struct RawPiece {
  int cell, face;
  std::vector<int> loop;  // raw point indices
};

// The face that holds plan point p, walking from face f towards it across the edge p lies beyond
// (a straight walk); -1 when the walk leaves the mesh or does not arrive.
int locateFace(const PowerPlan& plan, int f, const Vec2& p) {
  const auto& F = plan.wt.faces();
  for (int step = 0; step < 4 * plan.wt.numFaces() + 8 && f >= 0; ++step) {
    int worst = -1;
    double most = 0;
    for (int c = 0; c < 3; ++c) {
      const Vec2 a = plan.x[F(f, (c + 1) % 3)], b = plan.x[F(f, (c + 2) % 3)];
      const double s = cross2(b - a, p - a) / (b - a).norm();  // < 0: beyond the edge opposite c
      if (s < most) most = s, worst = c;
    }
    if (worst < 0) return f;
    const auto& ef = plan.edge_faces[plan.wt.faceEdges()(f, worst)];
    f = ef[0] == f ? ef[1] : ef[0];
  }
  return -1;
}

// Cell i's pieces: the faces around i and those that hold the dual vertices of its faces (a cell
// can lie away from its vertex when weights differ by more than the edge lengths squared), and
// beyond them every face the cell reaches through a side of positive length or a mesh vertex.
void collectCellPieces(const PowerPlan& plan, DualClipper& clipper, int i, double eps, std::vector<RawPiece>& out) {
  std::vector<int> queue = plan.vertex_faces[i], seen = queue;
  auto visit = [&](int g) {
    if (g >= 0 && std::find(seen.begin(), seen.end(), g) == seen.end()) {
      seen.push_back(g);
      queue.push_back(g);
    }
  };
  for (int f : plan.vertex_faces[i]) visit(locateFace(plan, f, plan.dual.row(f).head<2>().transpose()));
  for (size_t q = 0; q < queue.size(); ++q) {
    const int f = queue[q];
    const std::vector<ClipVertex> poly = clipper.piece(i, f);
    if (poly.size() < 3) continue;
    std::vector<Vec2> pts;
    for (const auto& v : poly) pts.push_back(clipper.at(v.raw));
    if (!(loopArea2(pts) > 0)) continue;
    RawPiece piece{i, f, {}};
    for (size_t k = 0; k < poly.size(); ++k) {
      piece.loop.push_back(poly[k].raw);
      if (poly[k].raw < static_cast<int>(plan.x.size()))  // a mesh vertex: the cell may go on around it
        for (int g : plan.vertex_faces[poly[k].raw]) visit(g);
      if (!poly[k].on_mesh_edge || (pts[(k + 1) % pts.size()] - pts[k]).norm() <= eps) continue;
      for (int g : plan.edge_faces[poly[k].side]) visit(g);
    }
    out.push_back(std::move(piece));
  }
}

// Union-find merge of raw points closer than eps (grid hashing); the representative of a cluster
// is its most constrained point (a corner before an edge crossing before a dual vertex).
std::vector<int> mergeClose(const std::vector<RawPoint>& raw, double eps) {
  std::vector<int> parent(raw.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  auto better = [&](int a, int b) { return std::make_pair(int(raw[a].kind), a) < std::make_pair(int(raw[b].kind), b); };
  auto cellOf = [&](const Vec2& p) { return std::make_pair(std::floor(p.x() / eps), std::floor(p.y() / eps)); };
  struct Hash {
    size_t operator()(const std::pair<double, double>& c) const {
      return std::hash<double>()(c.first) * 1000003u ^ std::hash<double>()(c.second);
    }
  };
  std::unordered_map<std::pair<double, double>, std::vector<int>, Hash> grid;
  for (size_t k = 0; k < raw.size(); ++k) grid[cellOf(raw[k].p)].push_back(static_cast<int>(k));
  for (size_t k = 0; k < raw.size(); ++k) {
    const auto c = cellOf(raw[k].p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        auto it = grid.find({c.first + dx, c.second + dy});
        if (it == grid.end()) continue;
        for (int m : it->second) {
          if ((raw[m].p - raw[k].p).norm() > eps) continue;
          const int a = find(static_cast<int>(k)), b = find(m);
          if (a == b) continue;
          if (better(a, b)) parent[b] = a;
          else parent[a] = b;
        }
      }
  }
  std::vector<int> rep(raw.size());
  for (size_t k = 0; k < raw.size(); ++k) rep[k] = find(static_cast<int>(k));
  return rep;
}

Eigen::Vector3d planBary(const std::vector<Vec2>& x, const Eigen::RowVector3i& face, const Vec2& p) {
  const Vec2 a = x[face[0]], b = x[face[1]], c = x[face[2]];
  const double area = cross2(b - a, c - a);
  const double lb = cross2(p - a, c - a) / area, lc = cross2(b - a, p - a) / area;
  return {1 - lb - lc, lb, lc};
}

CellPoint locate(const PowerPlan& plan, const RawPoint& r, int raw_index) {
  const auto& F = plan.wt.faces();
  CellPoint pt;
  if (r.kind == RawKind::Corner) {
    pt.face = r.face;
    pt.corner = raw_index;
    for (int c = 0; c < 3; ++c) pt.bary[c] = F(r.face, c) == raw_index ? 1.0 : 0.0;
    return pt;
  }
  pt.face = r.face;
  if (r.kind == RawKind::PowerVertex) {
    pt.bary = planBary(plan.x, F.row(r.face), r.p);
    return pt;
  }
  const int a = plan.lo(r.edge), b = plan.hi(r.edge);
  for (int c = 0; c < 3; ++c) pt.bary[c] = F(r.face, c) == a ? 1 - r.t : F(r.face, c) == b ? r.t : 0.0;
  if (plan.wt.isBoundaryEdge()[r.edge]) {
    int ca = 0;
    while (F(r.face, ca) != a) ++ca;
    const bool forward = F(r.face, (ca + 1) % 3) == b;  // the face runs a -> b
    pt.boundary_from = forward ? a : b;
    pt.boundary_to = forward ? b : a;
    pt.boundary_t = forward ? r.t : 1 - r.t;
  }
  return pt;
}

// Inserts into every side of f's pieces the points of f and of its neighbours that lie on it,
// so that pieces on either side of a side have the same points along it (no T-junctions).
void splitSides(std::vector<CellPiece>& pieces, const std::vector<size_t>& in_face, const std::vector<int>& near,
                const std::vector<Vec2>& at, double eps) {
  for (size_t k : in_face) {
    std::vector<int>& loop = pieces[k].loop;
    std::vector<int> out;
    for (size_t s = 0; s < loop.size(); ++s) {
      const int u = loop[s], v = loop[(s + 1) % loop.size()];
      out.push_back(u);
      const Vec2 d = at[v] - at[u];
      const double len2 = d.squaredNorm();
      std::vector<std::pair<double, int>> inside;
      for (int w : near) {
        if (std::find(loop.begin(), loop.end(), w) != loop.end()) continue;
        const double t = (at[w] - at[u]).dot(d) / len2;
        if (t <= 0 || t >= 1) continue;
        if ((at[u] + t * d - at[w]).norm() <= eps) inside.emplace_back(t, w);
      }
      std::sort(inside.begin(), inside.end());
      for (const auto& [t, w] : inside)
        if (out.back() != w) out.push_back(w);
    }
    loop = std::move(out);
  }
}

// The merged points and pieces, sides split at every point on them, tiny pieces dropped; checks
// that the pieces tile each face.
BlockCellSubdivision assemble(const PowerPlan& plan, const std::vector<RawPoint>& raw,
                              const std::vector<RawPiece>& raw_pieces, double eps) {
  const std::vector<int> rep = mergeClose(raw, eps);
  BlockCellSubdivision out;
  std::vector<int> id(raw.size(), -1);
  std::vector<Vec2> at;
  for (size_t k = 0; k < raw.size(); ++k) {
    const int r = rep[k];
    if (id[r] < 0 && raw[r].face >= 0) {
      id[r] = static_cast<int>(out.points.size());
      out.points.push_back(locate(plan, raw[r], r));
      at.push_back(raw[r].p);
    }
    id[k] = id[r];
  }
  const int nf = plan.wt.numFaces();
  std::vector<std::vector<size_t>> by_face(static_cast<size_t>(nf));
  for (const RawPiece& rp : raw_pieces) {
    CellPiece piece{rp.cell, rp.face, {}};
    for (int r : rp.loop)
      if (piece.loop.empty() || piece.loop.back() != id[r]) piece.loop.push_back(id[r]);
    while (piece.loop.size() > 1 && piece.loop.front() == piece.loop.back()) piece.loop.pop_back();
    if (piece.loop.size() < 3) continue;
    by_face[rp.face].push_back(out.pieces.size());
    out.pieces.push_back(std::move(piece));
  }
  for (int f = 0; f < nf; ++f) {
    std::vector<int> near;
    for (int k = 0; k < 3; ++k)
      for (int g : plan.edge_faces[plan.wt.faceEdges()(f, k)])
        if (g >= 0)
          for (size_t p : by_face[g]) near.insert(near.end(), out.pieces[p].loop.begin(), out.pieces[p].loop.end());
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());
    splitSides(out.pieces, by_face[f], near, at, eps);
    double covered = 0;
    for (size_t p : by_face[f]) {
      std::vector<Vec2> pts;
      for (int v : out.pieces[p].loop) pts.push_back(at[v]);
      covered += loopArea2(pts);
    }
    const double area = plan.wt.faceAreas()[f];
    if (!(std::abs(covered - area) <= 1e-6 * area))
      throw Error("the dual cells cover " + formatNumber(100 * covered / area) + "% of face " + std::to_string(f) +
                  " instead of 100% (they overlap or leave a gap: the triangulation is not regular for its weights "
                  "there); solve with method flips to make it so");
  }
  return out;
}

}  // namespace

double dualCellTolerance(const Eigen::MatrixX3d& shell) {
  const Eigen::MatrixX2d plan = shell.leftCols<2>();
  return std::max(1e-6, 1e-9 * (plan.colwise().maxCoeff() - plan.colwise().minCoeff()).norm());
}

BlockCellSubdivision dualBlockCells(const Eigen::MatrixX3d& shell, const Eigen::MatrixX3i& F,
                                    const Eigen::VectorXd& weights) {
  Eigen::MatrixX3d plan = shell;
  plan.col(2).setZero();
  const WeightedTriangulation wt(buildMesh(plan, F));
  if (weights.size() != wt.numVertices())
    throw Error("dual cells need one weight per vertex (" + std::to_string(weights.size()) + " for " +
                std::to_string(wt.numVertices()) + " vertices)");
  const double eps = dualCellTolerance(shell);
  PowerPlan power(wt, weights);
  DualClipper clipper(power);
  std::vector<RawPiece> pieces;
  for (int i = 0; i < wt.numVertices(); ++i) collectCellPieces(power, clipper, i, eps, pieces);
  std::stable_sort(pieces.begin(), pieces.end(), [](const RawPiece& a, const RawPiece& b) { return a.face < b.face; });
  BlockCellSubdivision out = assemble(power, clipper.raw(), pieces, eps);
  out.cells = BlockCells::Dual;
  return out;
}

BlockCellSubdivision packingBlockCells(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::VectorXd& radii) {
  const int nv = static_cast<int>(X.rows()), nf = static_cast<int>(F.rows());
  if (radii.size() != nv) throw Error("packing cells need one sphere radius per vertex");
  for (int i = 0; i < nv; ++i)
    if (!(radii[i] > 0)) throw Error("sphere " + std::to_string(i) + " has radius " + formatNumber(radii[i]) + ": a packing needs positive radii");
  const Incircles circles = faceIncircles(X, F);
  BlockCellSubdivision out;
  out.cells = BlockCells::Packing;
  for (int i = 0; i < nv; ++i) out.points.push_back({-1, Eigen::Vector3d::Zero(), i});
  std::unordered_map<std::uint64_t, int> tangency;  // directed edge (face order) -> point
  std::unordered_map<std::uint64_t, int> directed;
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) directed.emplace(pairKey(F(f, c), F(f, (c + 1) % 3)), f);
  for (int f = 0; f < nf; ++f) {
    if (!(circles.radius[f] > 0))
      throw Error("face " + std::to_string(f) + " of the packed mesh is degenerate: it has no incircle to cut along");
    int t[3];
    for (int c = 0; c < 3; ++c) {
      const int a = F(f, c), b = F(f, (c + 1) % 3);
      if (out.points[a].face < 0) {
        out.points[a].face = f;
        out.points[a].bary = Eigen::Vector3d::Unit(c);
      }
      auto it = tangency.find(pairKey(std::min(a, b), std::max(a, b)));
      if (it == tangency.end()) {
        const int lo = std::min(a, b), hi = std::max(a, b);
        const double s = radii[lo] / (radii[lo] + radii[hi]);  // from lo
        CellPoint p;
        p.face = f;
        p.bary[c] = a == lo ? 1 - s : s;
        p.bary[(c + 1) % 3] = a == lo ? s : 1 - s;
        p.bary[(c + 2) % 3] = 0;
        if (!directed.count(pairKey(b, a))) {
          p.boundary_from = a;
          p.boundary_to = b;
          p.boundary_t = p.bary[(c + 1) % 3];
        }
        out.points.push_back(p);
        it = tangency.emplace(pairKey(lo, hi), static_cast<int>(out.points.size()) - 1).first;
      }
      t[c] = it->second;  // on the edge from corner c to c + 1
    }
    const Eigen::Vector3d l(( X.row(F(f, 1)) - X.row(F(f, 2))).norm(), (X.row(F(f, 2)) - X.row(F(f, 0))).norm(),
                            (X.row(F(f, 0)) - X.row(F(f, 1))).norm());
    out.points.push_back({f, l / l.sum()});
    const int centre = static_cast<int>(out.points.size()) - 1;
    for (int c = 0; c < 3; ++c) out.pieces.push_back({F(f, c), f, {F(f, c), t[c], centre, t[(c + 2) % 3]}});
  }
  return out;
}

Eigen::VectorXd cellAreas(const BlockCellSubdivision& cells, const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F) {
  Eigen::VectorXd area = Eigen::VectorXd::Zero(X.rows());
  auto position = [&](int k) {
    const CellPoint& p = cells.points[k];
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) x += p.bary[c] * X.row(F(p.face, c)).transpose();
    if (cells.cells == BlockCells::Dual) x.z() = 0;
    return x;
  };
  for (const CellPiece& piece : cells.pieces) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    const Eigen::Vector3d o = position(piece.loop[0]);
    for (size_t k = 1; k + 1 < piece.loop.size(); ++k)
      n += (position(piece.loop[k]) - o).cross(position(piece.loop[k + 1]) - o);
    area[piece.cell] += 0.5 * n.norm();
  }
  return area;
}

}  // namespace ff
