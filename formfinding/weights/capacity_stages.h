#pragma once
// Newton on the capacity energy C: first directly, unrestricted (at most 15 steps); where that does
// not converge, held inside the dual metric polytope (Eq. 8) and continued outside it (DESIGN.md: C
// is smooth beyond Eq. 8 but not convex, so the stationary point reached there depends on where the
// outside stage starts). The direct attempt is what Newton inside Eq. 8 does while no step meets
// the polytope's boundary; where the inside stage would crawl along that boundary (the solution lies
// outside it), the direct attempt goes straight there: on the bench's disks at 1e5 vertices it
// reached the staged solve's weights to 1e-16 in 5 steps instead of 10 (random points: 7 instead
// of 9; bench/README.md).
//
// The inside stage is cut off as soon as it crawls along Eq. 8's boundary (every step cut short,
// the error unchanged: NewtonOptions::max_boundary_crawl; on random-point plans it would creep on
// for tens of iterations). When the outside stage then fails, the inside stage is resumed without
// the cut-off, up to where its line search stalls at the boundary, and the outside stage runs again
// from there: the start from which the outside stage of such plans used to converge.
// A start outside Eq. 8 skips the inside stage. options.enforce_dual_metric = false: outside only
// (one Newton, no direct attempt). The result's iterations and factorisations are those of every stage run.
// options.max_iterations caps each stage; a cap of at most 15 that stops the direct attempt ends the
// solve there (an iteration limit, not a reason to try the stages).
// Sizes: w0 #V. Never throws for a non-convergent solve; `newton` may throw (bad arguments).
#include <Eigen/Core>
#include <functional>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/capacity_weights.h"

namespace ff {

// One Newton on C from weights w0 with the given options (over the free weights or a chain
// closure's space: the caller's choice).
using CapacityNewton = std::function<CapacityResult(const Eigen::VectorXd& w0, const CapacityOptions& options)>;

struct StagedCapacity {
  CapacityResult result;             // converged, or the best iterate (smallest max_rel_area_error)
  bool outside_dual_metric = false;  // both stages ran and neither converged
};

// A cancelled stage (NewtonStatus::Cancelled) ends the solve at once with that status.
StagedCapacity solveCapacityAcrossEq8(const WeightedTriangulation& wt, const CapacityNewton& newton,
                                      const Eigen::VectorXd& w0, const CapacityOptions& options);

}  // namespace ff
