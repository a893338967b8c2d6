#pragma once
// Closed dual lengths: the plan's dual lengths l*(w) plus an affine extra term in a weight space's
// coordinates u (weight_space.h: w = offset + B u). With a plan's free chains the extra term is
// their ghost term (free_chains.h: ChainClosure::ghost_offset, ghost_jacobian), with which a chain
// edge's dual length is the closed one, from the inner power centre to the chain's dual point p_c.
// Both the compression constraints (compression_ipopt.h) and the feasibility LP
// (compression_feasibility.h) bound these. Sizes: #E rows, #U columns. Units: length.
#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/weight_space.h"

namespace ff {

// offset + jacobian * u (#E, #E x #U; an empty offset: no term).
struct ExtraDualLengths {
  Eigen::VectorXd offset;
  Eigen::SparseMatrix<double> jacobian;
  bool empty() const { return offset.size() == 0; }
};

// The derivative of the closed dual lengths l*(w(u)) + extra(u) in u (#E x #U): J B plus the extra
// term's jacobian (J = WeightedTriangulation::dualLengthJacobian; l* is affine in w for a fixed
// connectivity).
Eigen::SparseMatrix<double> closedDualLengthJacobian(const WeightedTriangulation& wt, const WeightSpace& space,
                                                     const ExtraDualLengths& extra);

// Throws ff::Error (naming `who`) unless extra is empty or has #E rows and #U columns.
void checkExtraDualLengths(const WeightedTriangulation& wt, const WeightSpace& space, const ExtraDualLengths& extra,
                           const char* who);

}  // namespace ff
