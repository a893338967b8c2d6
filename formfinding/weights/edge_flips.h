#pragma once
// Compression-only capacity weights by edge flips (de Goes et al. 2014, §6.1, as in Liu et al.
// 2013): alternate Newton on C (Eq. 16) with flips of interior edges whose dual length l* < 0,
// until no edge with a free endpoint has l* < -tolerance, or no valid flip is left.
//
// - Flips with the weights held are Lawson flips towards the regular (weighted Delaunay)
//   triangulation: only valid flips are made (the quad of the two triangles is strictly convex
//   and the new edge does not exist yet). Each Newton starts from the previous weights.
// - Vertex order and count never change; faces and edges do (the result carries the new mesh).
// - On a convex plan supported on its boundary the result is the regular triangulation of the
//   weighted vertices (same face set as CGAL's Regular_triangulation_2).
// Never throws for non-convergence: the result says what failed (Newton message, or the edges
// left negative, named by their vertex pairs). Throws ff::Error for bad arguments.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "formfinding/weights/capacity_weights.h"
#include "formfinding/weights/free_chains.h"
#include "formfinding/mesh/mesh.h"

namespace ff {

struct EdgeFlipOptions {
  CapacityOptions capacity;          // Newton on C for each round
  int max_rounds = 100;              // Newton + flip rounds
  void validate() const;
};

struct EdgeFlipProgress {
  int round;
  int flips;            // flips made so far
  int negative_edges;   // negative edges with a free endpoint after this round's Newton
  double capacity_error;  // this round's Newton error (CapacityResult::error)
};
using EdgeFlipCallback = std::function<bool(const EdgeFlipProgress&)>;  // false: cancel

struct EdgeFlipResult {
  TriMesh mesh;                  // the flipped mesh (same vertices, same order)
  Eigen::VectorXd weights;       // #V
  CapacityResult capacity;       // of the last Newton
  int rounds = 0;
  int flips = 0;
  int newton_iterations = 0;     // summed over rounds
  bool newton_converged = false; // the last Newton met the targets
  bool compression_only = false; // no negative edge with a free endpoint is left
  bool cancelled = false;
  std::vector<std::array<int, 2>> negative_edges;  // vertex pairs of the tension edges left
  Eigen::VectorXd closure_lengths;  // #E with free chains (ChainClosure::ghost of the weights), else empty
  std::string message;
  double seconds = 0;
};

// plan: planar (or any) triangle mesh; targets: #V (used at free vertices); fixed: #V flags
// (held at `initial`'s value, zero when initial is empty).
// closure: the plan's free chains (free_chains.h; null or none: every boundary vertex is fixed).
// With chains each Newton runs in the closure's space and a chain edge's dual length is the closed
// one (plus the ghost term). Chain edges are boundary edges and are never flipped; a flip keeps
// every edge id (the flipped edge keeps its own), so the closure of the plan stays valid on the
// flipped mesh. A chain edge left negative is reported with the others.
EdgeFlipResult solveWithEdgeFlips(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& fixed,
                                  const Eigen::VectorXd& initial = {}, const EdgeFlipOptions& options = {},
                                  const EdgeFlipCallback& progress = {}, const ChainClosure* closure = nullptr);

// Lawson flips of interior edges with a negative dual length (tension_rule.h's allowance) for
// fixed weights w (#V): repeatedly flips until none is negative or the negative ones cannot be
// flipped. Returns the number of flips; mesh connectivity is changed in place (garbage-free).
int flipNegativeEdges(TriMesh& mesh, const Eigen::VectorXd& w);

// Dual length of edge e of `mesh` for weights w (Eq. 4): the sum of the h of its one or two faces.
double edgeDualLength(const TriMesh& mesh, OpenMesh::EdgeHandle e, const Eigen::VectorXd& w);

}  // namespace ff
