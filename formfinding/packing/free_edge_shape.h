#pragma once
// The shape of a shell's free edges while it is packed (sphere_packing.h, PackingOptions::free_edges).
// A packing of a shell on a few supports is over-determined with its boundary vertices sliding
// along the boundary (E - V tangency conditions on a disk against 2V - B - P coordinates: more than
// three pins are too many). So the vertices of a free edge move on the surface, and the edge may
// move across its own line, but only as a whole: each chain's outward offsets follow one profile,
//   o_v = delta_c phi_v,
// o_v the signed distance in plan (x, y: the mesh is a shell over the plane z = 0) of vertex v
// from the free edge as it was, > 0 outward (away from the shell). The edge as it was is one circle
// (least squares) when every chain vertex is within 0.05 h of it, as arched edges and round
// openings are; else, near each of its vertices, the circle fitted to it and two neighbours on each
// side (a line where they are collinear). So an arc stays an arc and a smooth edge stays smooth.
// phi_v = 4 t (1 - t) for t the arc-length fraction, along an open chain as it was, of the vertex's
// foot on it (0 at the end supports: the arch changes its sag); phi_v = 1 on a closed chain (an
// opening grows or shrinks evenly). delta_c is not an unknown: one residual row per pair of
// consecutive movable chain vertices v, w,
//   r = (o_v phi_w - o_w phi_v) / h      (h: the packing's length unit, its mean edge length),
// is zero for every pair iff the offsets follow the profile, so a packing that meets them has the
// free edges' shapes up to one number each. Chain vertices that are Fixed (supports) have no rows.
// Anchor rows, one per movable chain vertex, a o_v / h with a = anchorWeight() (0 unless set), hold
// the edges where they are: the packing first packs as well as it can with them (the edges sliding
// along themselves), then without them, so an edge moves only as far as an exact packing needs.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "formfinding/packing/normal_equations_assembly.h"
#include "formfinding/packing/surface_retraction.h"

namespace ff {

struct FreeEdgeChain {
  std::vector<int> vertices;  // along the boundary; an open chain starts and ends at its supports
  bool closed = false;        // a boundary loop without support (first and last vertex adjacent)
};

class FreeEdgeShape {
 public:
  // The edges as they are at X (#V x 3), and their profiles. Throws ff::Error for a vertex id
  // outside 0..#V-1 or a chain of fewer than 3 vertices.
  // faces: #F x 3, counter-clockwise in plan (they tell which side of an edge is outward).
  FreeEdgeShape(const std::vector<FreeEdgeChain>& chains, const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& faces,
                const std::vector<VertexFreedom>& freedom, double h);

  int numRows() const { return static_cast<int>(pairs_.size() + anchors_.size()); }
  // The chain vertices of row k (2 for a shape row, 1 for an anchor row) into v; their number.
  int rowVertices(int k, int* v) const;
  void setAnchorWeight(double a) { anchor_ = a; }
  double anchorWeight() const { return anchor_; }
  // Row k at X with the vertices' tangent frames (T1, T2): r and its Jacobian in the tangential
  // coordinates (`coordinate` as PackingUnknowns::coordinate; 2 per Surface vertex, 1 per Curve one).
  void row(int k, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
           const std::vector<VertexFreedom>& freedom, const std::vector<int>& coordinate, ResidualBlock& out) const;
  // The largest |r| over the shape rows at X (0 without rows).
  double maxResidual(const Eigen::MatrixX3d& X) const;
  // The largest |o_v| over the chains' movable vertices at X: how far a free edge moved (a length).
  double maxOffset(const Eigen::MatrixX3d& X) const;

 private:
  // The edge near an original chain vertex: a circle (centre, radius, sign: +1 when outward is away
  // from the centre) or, with radius 0, the line through `centre` with outward normal `normal`.
  struct Local {
    Eigen::Vector2d centre, normal;
    double radius = 0, sign = 1;
  };
  struct Member {  // a chain vertex: its chain and place on it
    int chain = -1, index = -1;
  };
  static constexpr double kCircular = 0.05;  // a chain within this many h of one circle is that circle
  static Local fittedEdge(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& outward,
                          const Eigen::Vector2d& at, double length);
  static Local withSign(Local L, const Eigen::Vector2d& outward, const Eigen::Vector2d& at);
  static double maxDeviation(const Local& L, const std::vector<Eigen::Vector2d>& points);
  static std::vector<Local> edgeAsItWas(const std::vector<Eigen::Vector2d>& p, const std::vector<Eigen::Vector2d>& outward,
                                        bool closed, double length, double h);
  // A chain vertex's offset o and profile phi at X, with their gradients in its position.
  struct Place {
    double o = 0, phi = 1;
    Eigen::Vector3d grad_o = Eigen::Vector3d::Zero(), grad_phi = Eigen::Vector3d::Zero();
  };
  Place place(const Eigen::MatrixX3d& X, int v) const;

  std::vector<std::vector<Local>> local_;        // per chain, per original vertex
  std::vector<std::vector<Eigen::Vector2d>> at_;  // per chain, the original plan positions
  std::vector<bool> closed_;                      // per chain
  std::vector<Member> member_;                    // #V
  std::vector<std::array<int, 2>> pairs_;
  std::vector<int> anchors_;  // the movable chain vertices
  double anchor_ = 0;
  std::vector<std::vector<double>> arc_;           // per chain, the original arc length at each vertex
  double h_;
};

}  // namespace ff
