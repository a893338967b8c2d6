#pragma once
// The force diagram of a solved shell with its free chains closed (issue 14): the orthogonal dual
// of the weighted plan triangulation (de Goes et al. 2014, Fig. 1), one segment per edge, as
// WeightedTriangulation::dualSegments gives it, except on the edges of a free chain: there the
// segment runs from the plan triangle's dual vertex to the chain's dual point p_c
// (FreeEdgeFigures::dual_point), where the cells of the chain's vertices close. Every segment is
// orthogonal to its edge and |to - from| is the closed dual length |l*| of the solve
// (SelfSupportingResult::dual_lengths, closure included).
// Coordinates: the plan's x and y, in plan units.
// Failure: ff::Error when weights is not #V, or a chain names a vertex pair that is no edge.
//
// chainDualPoints recovers the chains and their p_c from a plan, its supports and the solve's
// weights alone (e.g. a result folder's vertices.csv, which has no chain list): the chains as
// closeFreeChains finds them (outward ones included, as Newton closes them), p_c from the weights'
// chain coordinates (WeightSpace::coordinates, least squares; exact for weights that close the
// chains). FreeEdgeFigures' vertices, closed and dual_point are set; forces and sag are not.
// Failure: ff::Error for sizes that disagree, ChainError for a straight or crossing chain (no
// solve has such a result).
#include <Eigen/Core>
#include <vector>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/self_supporting.h"

namespace ff {

struct ForceDiagramSegments {
  Eigen::MatrixX2d from, to;  // #E, in wt's edge order
  std::vector<int> chain;     // #E: the index into free_edges of the edge's chain, -1 off the chains
};

ForceDiagramSegments forceDiagramSegments(const WeightedTriangulation& wt, const Eigen::VectorXd& weights,
                                          const std::vector<FreeEdgeFigures>& free_edges);

std::vector<FreeEdgeFigures> chainDualPoints(const TriMesh& plan, const std::vector<bool>& support,
                                             const Eigen::VectorXd& weights);

}  // namespace ff
