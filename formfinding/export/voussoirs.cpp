#include "formfinding/export/voussoirs.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/export/plane_cut.h"
#include "formfinding/export/polygon_triangulation.h"
#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

const char* toString(BlockFaceKind kind) {
  switch (kind) {
    case BlockFaceKind::Top: return "top";
    case BlockFaceKind::Bottom: return "bottom";
    case BlockFaceKind::Joint: return "joint";
    case BlockFaceKind::Side: return "side";
    case BlockFaceKind::Cut: return "cut";
  }
  return "";
}

double polyhedronVolume(const std::vector<Eigen::Vector3d>& points, const std::vector<std::vector<int>>& loops,
                        const Eigen::Vector3d& origin) {
  double six = 0;
  for (const auto& loop : loops) {
    const Eigen::Vector3d a = points[loop[0]] - origin;
    for (size_t k = 1; k + 1 < loop.size(); ++k)
      six += a.dot((points[loop[k]] - origin).cross(points[loop[k + 1]] - origin));
  }
  return six / 6;
}

namespace {

std::uint64_t edgeKey(int a, int b) { return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b); }

std::vector<int> compact(const std::vector<int>& loop) {
  std::vector<int> out;
  for (int p : loop)
    if (out.empty() || out.back() != p) out.push_back(p);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

// The cell points on the two offset surfaces: top(k) = 2k, bottom(k) = 2k + 1 in the pool; a
// point inside a boundary edge also gets the point where its ruling bends (the side's diagonal).
class LiftedPoints {
 public:
  LiftedPoints(const BlockCellSubdivision& cells, const VoussoirInput& in, const Eigen::MatrixX3d& R,
               std::vector<Eigen::Vector3d>& pool)
      : cells_(cells) {
    const size_t n = cells.points.size();
    pool.resize(2 * n);
    corner_point_.assign(static_cast<size_t>(in.X.rows()), -1);
    for (size_t k = 0; k < n; ++k) {
      const CellPoint& p = cells.points[k];
      Eigen::Vector3d m, r;
      if (p.corner >= 0) {
        m = in.X.row(p.corner).transpose();
        r = R.row(p.corner).transpose();
        corner_point_[p.corner] = static_cast<int>(k);
      } else {
        m.setZero();
        r.setZero();
        for (int c = 0; c < 3; ++c) {
          m += p.bary[c] * in.X.row(in.F(p.face, c)).transpose();
          r += p.bary[c] * R.row(in.F(p.face, c)).transpose();
        }
      }
      pool[2 * k] = m + 0.5 * r;
      pool[2 * k + 1] = m - 0.5 * r;
    }
    middle_.assign(n, -1);
    for (size_t k = 0; k < n; ++k) {
      const CellPoint& p = cells.points[k];
      if (p.boundary_from < 0) continue;
      const Eigen::Vector3d below = in.X.row(p.boundary_from) - 0.5 * R.row(p.boundary_from);
      const Eigen::Vector3d above = in.X.row(p.boundary_to) + 0.5 * R.row(p.boundary_to);
      pool.push_back((1 - p.boundary_t) * below + p.boundary_t * above);
      middle_[k] = static_cast<int>(pool.size()) - 1;
    }
  }
  int top(int k) const { return 2 * k; }
  int bottom(int k) const { return 2 * k + 1; }
  int cornerPoint(int vertex) const { return corner_point_[vertex]; }
  // The ruling through cell point k from the upper to the lower surface, bent on a boundary side.
  std::vector<int> ruling(int k) const {
    if (middle_[k] >= 0) return {top(k), middle_[k], bottom(k)};
    return {top(k), bottom(k)};
  }
  // Where the ruling through k meets the diagonal of the side of boundary edge from -> to.
  int onDiagonal(int k, int from, int to) const {
    const CellPoint& p = cells_.points[k];
    if (p.corner == from) return bottom(k);
    if (p.corner == to) return top(k);
    return middle_[k];
  }

 private:
  const BlockCellSubdivision& cells_;
  std::vector<int> corner_point_;
  std::vector<int> middle_;
};

// A joint that ends inside a boundary edge bends its ruling there onto the side's diagonal. When
// the joint's next point lies closer to that end than 4 times the bend, the bent wall would fold
// over itself: the next point is moved onto the end (the cell gains or loses a sliver narrower
// than the bend), provided every piece that holds it lies in the end's own face and stays simple.
BlockCellSubdivision unfoldBoundaryJoints(const BlockCellSubdivision& cells, const VoussoirInput& in,
                                          const Eigen::MatrixX3d& R) {
  auto mid = [&](int k) {
    const CellPoint& p = cells.points[k];
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (int c = 0; c < 3; ++c) m += p.bary[c] * in.X.row(in.F(p.face, c)).transpose();
    return m;
  };
  auto bend = [&](int k) {
    const CellPoint& p = cells.points[k];
    const Eigen::Vector3d below = in.X.row(p.boundary_from) - 0.5 * R.row(p.boundary_from);
    const Eigen::Vector3d above = in.X.row(p.boundary_to) + 0.5 * R.row(p.boundary_to);
    return ((1 - p.boundary_t) * below + p.boundary_t * above - mid(k)).norm();
  };
  std::unordered_map<std::uint64_t, int> side_cell;
  std::vector<std::vector<int>> holders(cells.points.size());
  for (size_t q = 0; q < cells.pieces.size(); ++q) {
    const auto& loop = cells.pieces[q].loop;
    for (size_t k = 0; k < loop.size(); ++k) {
      side_cell[edgeKey(loop[k], loop[(k + 1) % loop.size()])] = cells.pieces[q].cell;
      holders[loop[k]].push_back(static_cast<int>(q));
    }
  }
  BlockCellSubdivision out = cells;
  for (const CellPiece& piece : cells.pieces)
    for (size_t k = 0; k < piece.loop.size(); ++k) {
      const int u = piece.loop[k], w = piece.loop[(k + 1) % piece.loop.size()];
      for (const auto& [end, next] : {std::make_pair(u, w), std::make_pair(w, u)}) {
        const CellPoint& e = cells.points[end];
        const CellPoint& n = cells.points[next];
        auto other = side_cell.find(edgeKey(w, u));
        if (e.boundary_from < 0 || n.boundary_from >= 0 || n.corner >= 0 || other == side_cell.end() ||
            other->second == piece.cell || !((mid(next) - mid(end)).norm() < 4 * bend(end)))
          continue;
        std::vector<std::pair<int, std::vector<int>>> moved;  // (piece, its loop with next at end)
        bool simple = !holders[next].empty();
        for (int q : holders[next]) {
          std::vector<int> loop = out.pieces[q].loop;
          std::replace(loop.begin(), loop.end(), next, end);
          loop = compact(loop);
          std::vector<int> sorted = loop;
          std::sort(sorted.begin(), sorted.end());
          simple = simple && out.pieces[q].face == e.face &&
                   std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
          moved.emplace_back(q, std::move(loop));
        }
        if (!simple) continue;
        for (auto& [q, loop] : moved) {
          out.pieces[q].loop = std::move(loop);
          holders[end].push_back(q);
        }
        holders[next].clear();
      }
    }
  out.pieces.erase(std::remove_if(out.pieces.begin(), out.pieces.end(), [](const CellPiece& p) { return p.loop.size() < 3; }),
                   out.pieces.end());
  return out;
}

// Area of a piece measured in its face's barycentric coordinates (proportional to its area).
double baryArea(const BlockCellSubdivision& cells, const CellPiece& piece) {
  double a = 0;
  for (size_t k = 0; k < piece.loop.size(); ++k) {
    const Eigen::Vector3d& p = cells.points[piece.loop[k]].bary;
    const Eigen::Vector3d& q = cells.points[piece.loop[(k + 1) % piece.loop.size()]].bary;
    a += p[1] * q[2] - p[2] * q[1];
  }
  return a;
}

// Refuses a thickness that folds either offset surface over, naming the vertex whose block the
// fold is in (the largest piece of the folded face).
void requireNoFold(const BlockCellSubdivision& cells, const VoussoirInput& in, const Eigen::MatrixX3d& R) {
  std::vector<int> folded(static_cast<size_t>(in.F.rows()), 0);
  bool any = false;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    const Eigen::Vector3d n = faceNormal(in.X, in.F, f);
    for (const double s : {0.5, -0.5}) {
      Eigen::Vector3d p[3];
      for (int c = 0; c < 3; ++c) p[c] = in.X.row(in.F(f, c)) + s * R.row(in.F(f, c));
      if (!(triangleNormal(p[0], p[1], p[2]).dot(n) > 0)) folded[f] = s > 0 ? 1 : -1;
    }
    any = any || folded[f] != 0;
  }
  if (!any) return;
  int vertex = -1, face = -1;
  double best = -1;
  for (const CellPiece& piece : cells.pieces) {
    if (!folded[piece.face]) continue;
    const double a = baryArea(cells, piece);
    if (a > best) best = a, vertex = piece.cell, face = piece.face;
  }
  throw Error("the thickness " + formatNumber(in.thickness[vertex]) + " at vertex " + std::to_string(vertex) +
              " makes the two surfaces of its block cross: the " + (folded[face] > 0 ? "upper" : "lower") +
              " offset surface folds over at face " + std::to_string(face) +
              " (thicker than the curvature there allows); use a smaller thickness");
}

// Builds the faces of every cell's block from the pieces (before the springer cuts).
class BlockAssembler {
 public:
  BlockAssembler(const BlockCellSubdivision& cells, const LiftedPoints& lifted, int num_vertices)
      : cells_(cells), lifted_(lifted), faces_(static_cast<size_t>(num_vertices)) {}

  void run() {
    std::unordered_map<std::uint64_t, int> sides;
    for (size_t p = 0; p < cells_.pieces.size(); ++p) {
      const auto& loop = cells_.pieces[p].loop;
      for (size_t k = 0; k < loop.size(); ++k) sides[edgeKey(loop[k], loop[(k + 1) % loop.size()])] = static_cast<int>(p);
    }
    for (size_t p = 0; p < cells_.pieces.size(); ++p) {
      const CellPiece& piece = cells_.pieces[p];
      auto& faces = faces_[piece.cell];
      BlockFace top{BlockFaceKind::Top, -1, {}}, bottom{BlockFaceKind::Bottom, -1, {}};
      for (int k : piece.loop) top.loop.push_back(lifted_.top(k));
      for (auto it = piece.loop.rbegin(); it != piece.loop.rend(); ++it) bottom.loop.push_back(lifted_.bottom(*it));
      faces.push_back(std::move(top));
      faces.push_back(std::move(bottom));
      for (size_t k = 0; k < piece.loop.size(); ++k) {
        const int u = piece.loop[k], v = piece.loop[(k + 1) % piece.loop.size()];
        auto other = sides.find(edgeKey(v, u));
        if (other == sides.end()) {
          boundarySide(piece, u, v);
        } else if (cells_.pieces[other->second].cell != piece.cell && u < v) {
          jointWall(piece.cell, cells_.pieces[other->second].cell, u, v);
        }
      }
    }
  }
  std::vector<std::vector<BlockFace>>& faces() { return faces_; }
  std::vector<BlockJoint>& joints() { return joints_; }

 private:
  // The ruled wall through side u -> v of cell i (outward from i), in triangles; the neighbour
  // j gets the same triangles reversed.
  void jointWall(int i, int j, int u, int v) {
    const std::uint64_t key = edgeKey(std::min(i, j), std::max(i, j));
    auto it = joint_index_.find(key);
    if (it == joint_index_.end()) {
      BlockJoint joint;
      joint.vertex_a = std::min(i, j);
      joint.vertex_b = std::max(i, j);
      joints_.push_back(joint);
      it = joint_index_.emplace(key, static_cast<int>(joints_.size()) - 1).first;
    }
    const std::vector<int> ru = lifted_.ruling(u), rv = lifted_.ruling(v);
    std::vector<std::vector<int>> triangles;
    size_t a = 0, b = 0;
    for (; a + 1 < ru.size(); ++a) triangles.push_back({rv[b], ru[a], ru[a + 1]});
    for (; b + 1 < rv.size(); ++b) triangles.push_back({rv[b + 1], rv[b], ru[a]});
    for (auto& t : triangles) {
      faces_[i].push_back({BlockFaceKind::Joint, it->second, t});
      std::reverse(t.begin(), t.end());
      faces_[j].push_back({BlockFaceKind::Joint, it->second, t});
    }
  }
  // The part of the shell solid's side over side u -> v, which lies on a boundary edge.
  void boundarySide(const CellPiece& piece, int u, int v) {
    const CellPoint& pu = cells_.points[u];
    const CellPoint& pv = cells_.points[v];
    int from = pu.boundary_from >= 0 ? pu.boundary_from : pv.boundary_from;
    int to = pu.boundary_from >= 0 ? pu.boundary_to : pv.boundary_to;
    if (from < 0 && pu.corner >= 0 && pv.corner >= 0) from = pu.corner, to = pv.corner;
    const bool on_edge = from >= 0 && (pu.corner < 0 || pu.corner == from || pu.corner == to) &&
                         (pv.corner < 0 || pv.corner == from || pv.corner == to) &&
                         (pu.boundary_from < 0 || (pu.boundary_from == from && pu.boundary_to == to)) &&
                         (pv.boundary_from < 0 || (pv.boundary_from == from && pv.boundary_to == to));
    if (!on_edge)
      throw Error("the cell of vertex " + std::to_string(piece.cell) + " has an open side in face " +
                  std::to_string(piece.face) + " (the cells do not match there)");
    const int mu = lifted_.onDiagonal(u, from, to), mv = lifted_.onDiagonal(v, from, to);
    for (std::vector<int> loop : {std::vector<int>{lifted_.top(v), lifted_.top(u), mu, mv},
                                  std::vector<int>{mv, mu, lifted_.bottom(u), lifted_.bottom(v)}}) {
      loop = compact(loop);
      if (loop.size() >= 3) faces_[piece.cell].push_back({BlockFaceKind::Side, -1, loop});
    }
  }

  const BlockCellSubdivision& cells_;
  const LiftedPoints& lifted_;
  std::vector<std::vector<BlockFace>> faces_;
  std::vector<BlockJoint> joints_;
  std::unordered_map<std::uint64_t, int> joint_index_;
};

std::vector<std::vector<int>> loopsOf(const std::vector<BlockFace>& faces) {
  std::vector<std::vector<int>> loops;
  for (const BlockFace& f : faces) loops.push_back(f.loop);
  return loops;
}

void requireClosed(const Block& block) {
  std::unordered_map<std::uint64_t, int> count;
  for (const BlockFace& f : block.faces)
    for (size_t k = 0; k < f.loop.size(); ++k) ++count[edgeKey(f.loop[k], f.loop[(k + 1) % f.loop.size()])];
  for (const auto& [key, n] : count) {
    const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
    auto it = count.find(edgeKey(b, a));
    if (n != 1 || it == count.end() || it->second != 1)
      throw Error("the block of vertex " + std::to_string(block.vertex) + " is not a closed solid (edge " +
                  std::to_string(a) + "-" + std::to_string(b) + ")");
  }
}

// The closed offset solid of the whole shell, as `export --thickness` builds it.
double shellSolidVolume(const VoussoirInput& in, const Eigen::MatrixX3d& R) {
  std::vector<Eigen::Vector3d> p;
  const Eigen::Index n = in.X.rows();
  for (Eigen::Index i = 0; i < n; ++i) p.push_back(in.X.row(i) + 0.5 * R.row(i));
  for (Eigen::Index i = 0; i < n; ++i) p.push_back(in.X.row(i) - 0.5 * R.row(i));
  const int ni = static_cast<int>(n);
  std::vector<std::vector<int>> loops;
  std::unordered_map<std::uint64_t, int> directed;
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) directed.emplace(edgeKey(in.F(f, c), in.F(f, (c + 1) % 3)), 1);
  for (Eigen::Index f = 0; f < in.F.rows(); ++f) {
    loops.push_back({in.F(f, 0), in.F(f, 1), in.F(f, 2)});
    loops.push_back({in.F(f, 0) + ni, in.F(f, 2) + ni, in.F(f, 1) + ni});
    for (int c = 0; c < 3; ++c) {
      const int a = in.F(f, c), b = in.F(f, (c + 1) % 3);
      if (directed.count(edgeKey(b, a))) continue;
      loops.push_back({b, a, a + ni});
      loops.push_back({b, a + ni, b + ni});
    }
  }
  return polyhedronVolume(p, loops, in.X.colwise().mean().transpose());
}

// Joint normals and angles (from the springer's side where one is cut), the blocks' maxima, and
// the free blocks that reach below a neighbouring support plane.
void measureJoints(Voussoirs& out, const VoussoirInput& in, const std::vector<int>& block_of) {
  std::unordered_map<std::uint64_t, int> edges;  // (lo, hi) of every mesh edge
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int c = 0; c < 3; ++c)
      edges.emplace(edgeKey(std::min(in.F(f, c), in.F(f, (c + 1) % 3)), std::max(in.F(f, c), in.F(f, (c + 1) % 3))), 1);
  std::vector<Eigen::Vector3d> sum_a(out.joints.size(), Eigen::Vector3d::Zero()), sum_b = sum_a;
  for (const Block& block : out.blocks)
    for (const BlockFace& f : block.faces) {
      if (f.kind != BlockFaceKind::Joint) continue;
      std::vector<Eigen::Vector3d> loop;
      for (int p : f.loop) loop.push_back(out.points[p]);
      (block.vertex == out.joints[f.joint].vertex_a ? sum_a : sum_b)[f.joint] += newellNormal(loop);
    }
  const double tol = 1e-9 * in.thickness.mean();
  std::vector<char> below(out.blocks.size(), 0);
  for (size_t k = 0; k < out.joints.size(); ++k) {
    BlockJoint& joint = out.joints[k];
    joint.block_a = block_of[joint.vertex_a];
    joint.block_b = block_of[joint.vertex_b];
    Block& a = out.blocks[joint.block_a];
    Block& b = out.blocks[joint.block_b];
    const Eigen::Vector3d N = (b.springer && !a.springer) ? Eigen::Vector3d(-sum_b[k]) : sum_a[k];
    joint.area = 0.5 * N.norm();
    if (!(joint.area > 0)) continue;
    joint.normal = N.normalized();
    joint.member = edges.count(edgeKey(joint.vertex_a, joint.vertex_b)) > 0;
    if (!joint.member) continue;
    const Eigen::Vector3d e = in.X.row(joint.vertex_b) - in.X.row(joint.vertex_a);
    joint.angle_deg = std::atan2(joint.normal.cross(e).norm(), std::abs(joint.normal.dot(e))) * 180 / M_PI;
    a.max_joint_angle_deg = std::max(a.max_joint_angle_deg, joint.angle_deg);
    b.max_joint_angle_deg = std::max(b.max_joint_angle_deg, joint.angle_deg);
    if (a.springer == b.springer) continue;
    const Block& s = a.springer ? a : b;
    const int free_block = a.springer ? joint.block_b : joint.block_a;
    for (const BlockFace& f : out.blocks[free_block].faces)
      for (int p : f.loop)
        if (out.points[p].z() < s.support_height - tol) below[free_block] = 1;
  }
  out.free_blocks_below_support = static_cast<int>(std::count(below.begin(), below.end(), 1));
}

}  // namespace

Voussoirs buildVoussoirs(const BlockCellSubdivision& cells, const VoussoirInput& in) {
  const Eigen::Index nv = in.X.rows();
  if (in.thickness.size() != nv) throw Error("blocks need one thickness per vertex");
  for (Eigen::Index i = 0; i < nv; ++i)
    if (!(in.thickness[i] > 0) || !std::isfinite(in.thickness[i]))
      throw Error("the thickness at vertex " + std::to_string(i) + " is " + formatNumber(in.thickness[i]) +
                  ": it must be a positive number");
  const Eigen::MatrixX3d N = vertexNormals(in.X, in.F);
  const Eigen::MatrixX3d R = N.array().colwise() * in.thickness.array();
  requireNoFold(cells, in, R);
  const BlockCellSubdivision unfolded = unfoldBoundaryJoints(cells, in, R);

  Voussoirs out;
  out.cells = cells.cells;
  const LiftedPoints lifted(unfolded, in, R, out.points);
  BlockAssembler assembler(unfolded, lifted, static_cast<int>(nv));
  assembler.run();
  out.joints = std::move(assembler.joints());
  std::vector<int> block_of(static_cast<size_t>(nv), -1);
  for (Eigen::Index i = 0; i < nv; ++i) {
    std::vector<BlockFace>& faces = assembler.faces()[i];
    if (faces.empty()) continue;
    Block block;
    block.vertex = static_cast<int>(i);
    block.springer = !in.support.empty() && in.support[i];
    block.support_height = in.X(i, 2);
    block.faces = std::move(faces);
    requireClosed(block);
    block.volume = polyhedronVolume(out.points, loopsOf(block.faces), out.points[block.faces[0].loop[0]]);
    block_of[i] = static_cast<int>(out.blocks.size());
    out.blocks.push_back(std::move(block));
  }
  // The springer cuts move points near a support plane onto it: the volumes are measured after
  // all of them.
  const double diag = (in.X.colwise().maxCoeff() - in.X.colwise().minCoeff()).norm();
  PlaneCutter cutter(out.points, std::max(2e-7, 1e-10 * diag));  // no cut edge shorter (OCCT: 1e-7)
  for (Block& block : out.blocks) {
    if (!block.springer) continue;
    std::vector<BlockFace> kept;
    for (CutFace& f : cutter.keepAbove(loopsOf(block.faces), block.support_height)) {
      const BlockFace source = f.source >= 0 ? block.faces[f.source] : BlockFace{BlockFaceKind::Cut, -1, {}};
      kept.push_back({source.kind, source.joint, std::move(f.loop)});
    }
    block.cut_volume = block.volume;  // the whole block until it is measured again below
    block.faces = std::move(kept);
    requireClosed(block);
  }
  for (Block& block : out.blocks) {
    block.volume = polyhedronVolume(out.points, loopsOf(block.faces), out.points[block.faces[0].loop[0]]);
    if (block.springer) {
      block.cut_volume -= block.volume;
      out.cut_volume += block.cut_volume;
    }
    if (!(block.volume > 0))
      throw Error("the block of vertex " + std::to_string(block.vertex) + " has no volume (volume " +
                  formatNumber(block.volume) + "): its surfaces cross; use a smaller thickness");
    for (const BlockFace& f : block.faces)
      if (f.kind == BlockFaceKind::Top) {
        std::vector<Eigen::Vector3d> loop;
        for (int p : f.loop) loop.push_back(out.points[p]);
        block.top_area += 0.5 * newellNormal(loop).norm();
      }
  }
  measureJoints(out, in, block_of);
  out.shell_solid_volume = shellSolidVolume(in, R);
  return out;
}

JointAngleSummary summarizeJointAngles(const Voussoirs& blocks, double friction_deg) {
  std::vector<double> angles;
  JointAngleSummary s;
  for (const BlockJoint& j : blocks.joints) {
    if (!(j.area > 0)) continue;
    if (j.member) angles.push_back(j.angle_deg);
    else ++s.without_member;
  }
  s.count = static_cast<int>(angles.size());
  if (angles.empty()) return s;
  std::sort(angles.begin(), angles.end());
  s.max_deg = angles.back();
  const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(angles.size())));
  s.p95_deg = angles[std::max<size_t>(rank, 1) - 1];
  s.over_friction = static_cast<int>(angles.end() - std::upper_bound(angles.begin(), angles.end(), friction_deg));
  return s;
}

}  // namespace ff
