#pragma once
// Newton on the capacity energy C held inside the dual metric polytope (Eq. 8) and, where that does
// not converge, continued outside it (DESIGN.md: C is smooth beyond Eq. 8 but not convex, so the
// stationary point reached there depends on where the outside stage starts).
//
// The inside stage is cut off as soon as it crawls along Eq. 8's boundary (every step cut short,
// the error unchanged: NewtonOptions::max_boundary_crawl; on random-point plans it would creep on
// for tens of iterations). When the outside stage then fails, the inside stage is resumed without
// the cut-off, up to where its line search stalls at the boundary, and the outside stage runs again
// from there: the start from which the outside stage of such plans used to converge.
// A start outside Eq. 8 skips the inside stage. options.enforce_dual_metric = false: outside only.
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
