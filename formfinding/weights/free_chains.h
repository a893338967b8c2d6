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
// Closure without ghost geometry: the dual segment of a chain edge ij runs from the inner power
// centre (the plan triangle's) to p_c, so its dual length is the plan's one-sided l*_ij plus the
// signed distance from p_c to the edge's line (positive outside the plan). That is all the ghost
// triangles of the chain's polygon would contribute: every chord inside the polygon would have
// dual length 0. ChainClosure gives that term, affine in the unknowns, so that dual lengths, the
// lift and the constraints l*_e >= 0 of the closed plan are
//     l*_closed(u) = l*_plan(w(u)) + ghost(u),   ghost(u) = ghost_offset + ghost_jacobian * u,
// exact to round-off (p_c comes straight from the chain's parameters, no sliver triangle between).
// The capacity energy C stays the plan's own (its cells clipped by the plan): the chain's region
// outside the plan carries no load and is nobody's target.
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
  std::vector<FreeChain> chains;
  WeightSpace space;            // supports w = 0; each free interior vertex one column (in vertex
                                // order), then each chain's columns (FreeChain::first_column)
  // p_c of chain c = point_offset[c] + point_basis[c] * (its columns of u): plan coordinates.
  std::vector<Eigen::Vector2d> point_offset;
  std::vector<Eigen::Matrix2Xd> point_basis;
  // The term the closure adds to the plan's dual lengths (#E of the plan, edge ids as the plan's):
  // non-zero on chain edges only. Sparse #E x #U.
  Eigen::VectorXd ghost_offset;
  Eigen::SparseMatrix<double> ghost_jacobian;
  // #E: true for the edges of a chain (their vertices' cells close at p_c).
  std::vector<bool> chain_edge;

  bool hasChains() const { return !chains.empty(); }
  Eigen::Vector2d dualPoint(int c, const Eigen::VectorXd& u) const;
  Eigen::VectorXd ghost(const Eigen::VectorXd& u) const { return ghost_offset + ghost_jacobian * u; }

  // The weights w (#V, the space's at coordinates u) with the free vertices of every open chain
  // recomputed from the chain's dual point p_c(u): walking from its first support,
  //     w_b = w_a + (x_b - x_a) . (x_b + x_a - 2 p_c)     (equal power distance to p_c),
  // and the mismatch left at its last support (the round-off of p_c) spread over the chain in
  // proportion to arc length. The same weights to round-off, but the power distances of
  // consecutive chain vertices agree to the round-off of their own (small) weights instead of that
  // of the space's large intermediate terms (|2 p_c . x| >> |w|), which is what keeps the chain
  // vertices' cells closed, i.e. their horizontal equilibrium. Closed chains are left as they are.
  // Throws ff::Error for wrong sizes.
  Eigen::VectorXd consistentWeights(const TriMesh& plan, const Eigen::VectorXd& w, const Eigen::VectorXd& u) const;
};

// Closes every free chain of the plan. A plan without free boundary vertices gives no chain,
// a zero ghost term and WeightSpace::allBut(support). Throws ChainError for a straight or crossing
// chain, and for an outward one unless close_outward (the first one found); ff::Error for bad
// arguments. An outward chain's closure is the same affine term: its dual point lies on the plan's
// side, so the chain's edges get negative closed dual lengths (tension members, plain Newton only).
ChainClosure closeFreeChains(const TriMesh& plan, const std::vector<bool>& support, bool close_outward = false);

}  // namespace ff
