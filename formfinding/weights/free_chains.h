#pragma once
// Free chains: boundary vertices of a plan that are not supports (open edges, openings), closed by
// one dual point each so that they are in horizontal equilibrium with zero reaction (issue 14,
// DESIGN.md "Free (unsupported) boundary vertices").
//
// A free chain is a maximal run of boundary edges between two supports (both ends supports, every
// vertex between them free), or a whole boundary loop without a support (a closed chain: an
// opening, an oculus). In the force diagram the region outside a chain is one dual point p_c where
// the dual segments of the chain's edges end. In weights: every vertex of the chain, its end
// supports included, has the same power distance to p_c,
//     w_i = |x_i - p_c|^2 - R_c,   i.e. w_i = |x_i|^2 - 2 p_c . x_i + q_c   (q_c = |p_c|^2 - R_c),
// affine in (p_c, q_c). Supports keep w = 0, which leaves 1 free parameter for a chain between two
// supports, 2 for a loop with one support and 3 for a closed chain.
//
// The construction reuses the whole weighted-triangulation code: each chain's polygon (its vertices
// in boundary order, closed by the chord between its end supports) is triangulated outside the
// plan by ghost faces. For every w in the weight space all ghost faces share the power centre p_c,
// so every chord inside a ghost polygon has dual length 0 (no force) and the chain's edges become
// interior edges whose duals run from the inner power centre to p_c: the chain vertices' dual
// cells close. Delta^w, C (Eq. 16), dual lengths and areas are those of the closed mesh.
//
// Shapes: a chain's polygon must have positive area in boundary order (the chain arches inward, its
// polygon lies outside the plan). A straight chain (zero area) has no closure at all: the duals of
// its edges are parallel and meet only at infinity. A chain that bulges outward (negative area) can
// be closed only with tension along it. A chain whose polygon crosses itself has no closure either.
// Coordinates: the plan's x and y (its z is ignored); lengths in plan units, weights in length^2.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/mesh.h"
#include "formfinding/weights/weight_space.h"

namespace ff {

struct FreeChain {
  std::vector<int> vertices;   // in the order of the plan's boundary halfedges; an open chain
                               // starts and ends at a support (the same one for a loop with one support)
  bool closed = false;         // a boundary loop without any support
  int first_column = 0;        // its parameters in ChainClosure::space: columns [first, first + count)
  int columns = 0;             // 1 (between two supports), 2 (a loop with one support), 3 (closed)
  int freeVertices() const { return static_cast<int>(vertices.size()) - (closed ? 0 : 2); }
};

// The chains of a plan for its support flags (#V), in boundary-loop order. No chain where every
// boundary vertex is a support. Throws ff::Error for a wrong flag count.
std::vector<FreeChain> findFreeChains(const TriMesh& plan, const std::vector<bool>& support);

enum class ChainShape { Inward, Straight, Outward, Crossing };
const char* toString(ChainShape s);
// The shape of a chain's polygon (see the top of this header); relative tolerance for "straight":
// |area| <= 1e-9 * (chain length)^2.
ChainShape chainShape(const TriMesh& plan, const FreeChain& chain);

// A chain that cannot be closed as asked: what it is, and which chain (index into chains).
class ChainError : public Error {
 public:
  ChainError(const std::string& message, ChainShape shape, int chain) : Error(message), shape(shape), chain(chain) {}
  ChainShape shape;
  int chain;
};
// "the free chain between supports 4 and 17 (12 free vertices) is straight ..." with the fix.
std::string describeChainProblem(const TriMesh& plan, const FreeChain& chain, ChainShape shape);

struct ChainClosure {
  TriMesh mesh;                 // the plan plus ghost faces: the plan's vertex, edge and face ids are
                                // unchanged; ghost edges and faces come after them
  int plan_edges = 0, plan_faces = 0;
  std::vector<FreeChain> chains;
  WeightSpace space;            // supports w = 0; each free interior vertex one column (in vertex
                                // order), then each chain's columns (FreeChain::first_column)
  std::vector<bool> chord;      // #E(mesh): a ghost edge (its dual length is 0 for every w in space,
                                // up to round-off)
  bool hasChains() const { return !chains.empty(); }
  // The dual point p_c of chain c for weights w (#V) in the space (least squares over the chain's
  // vertices: exact for w in the space). Plan coordinates.
  Eigen::Vector2d dualPoint(int c, const Eigen::VectorXd& w) const;
};

// Closes every free chain of the plan. A plan without free boundary vertices gives the plan itself,
// no ghost faces and WeightSpace::allBut(support). Throws ChainError for a straight, outward or
// crossing chain (the first one found), ff::Error for bad arguments.
ChainClosure closeFreeChains(const TriMesh& plan, const std::vector<bool>& support);

}  // namespace ff
