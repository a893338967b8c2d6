#pragma once
// Weights w with prescribed dual cell areas (de Goes et al. 2014, §5.1, Theorem 13): Newton on
// the convex capacity energy C (Eq. 16) over the free vertices, the other weights held fixed.
//
// - With no fixed vertex, the targets must sum to the mesh area (Eq. 15); the gauge (w up to a
//   constant) is fixed during the solve and the result is normalised to mean 0.
// - With fixed vertices (e.g. the supports of a shell, w = 0), only free vertices have targets;
//   the fixed vertices' cells take the remaining area.
// - The line search keeps the iterates inside the dual metric polytope (Eq. 8) unless
//   enforce_dual_metric is false, which lets C leave its convex domain (a designer's option).
// Units: targets and areas in length^2, weights in length^2. Never throws for a non-convergent
// solve: the result says converged = false with a message; throws ff::Error for bad arguments.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "formfinding/mesh/weighted_triangulation.h"
#include "solver/newton.h"

namespace ff {

struct CapacityOptions {
  bool enforce_dual_metric = true;
  // Converged when the error, max |grad C|_inf / mean target area (over free vertices: max_i
  // |a*_i - target_i| / mean target), is <= relative_tolerance, or when it stops falling (two
  // Newton steps in a row that do not halve it) at or below roundoff_factor * relative_tolerance:
  // the round-off floor of a* on large or irregular plans, which more iterations cannot lower.
  double relative_tolerance = 1e-13;
  double roundoff_factor = 1e3;
  // Inside Eq. 8: stop after this many steps in a row that crawl along its boundary
  // (NewtonOptions::max_boundary_crawl; 0: crawl on until the line search stalls).
  int max_boundary_crawl = 2;
  int max_iterations = 100;
  // Newton's factor reuse (newton.h, NewtonOptions::reuse_factor / factor): CG preconditioned by an
  // earlier Hessian's factor before factorising; factor: a caller-owned factor (kept across the
  // stages of a solve, offered to its lift, or kept across solves of the same plan by a
  // ShellSession), nullptr for each Newton run's own.
  bool reuse_factor = true;
  SparseCholesky* factor = nullptr;
  void validate() const;
};

struct CapacityResult {
  Eigen::VectorXd weights;      // #V
  Eigen::VectorXd dual_areas;   // #V, a*(weights)
  int iterations = 0;
  bool converged = false;
  double error = 0;               // the convergence test's error (CapacityOptions), also what progress reports
  bool at_roundoff = false;       // converged at the round-off floor above relative_tolerance
  bool crawled = false;           // stopped crawling along Eq. 8's boundary (capacity_stages.h)
  double max_abs_area_error = 0;   // over free vertices
  double max_rel_area_error = 0;   // over free vertices, |a* - target| / |target|
  double seconds = 0;
  int factorizations = 0;         // numeric factorisations of Newton's Hessian
  int cg_steps = 0;               // Newton steps solved by CG with an earlier factor
  NewtonStatus status = NewtonStatus::MaxIterations;
  std::string message;
};

// progress: after every Newton step, its gradient_norm being the error above (relative).
// targets: #V (entries of fixed vertices are ignored). fixed: #V flags, or empty for all free.
// initial: #V starting weights (fixed entries are the prescribed values), or empty for zeros.
CapacityResult solveCapacityWeights(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const std::vector<bool>& fixed = {}, const Eigen::VectorXd& initial = {},
                                    const CapacityOptions& options = {}, const NewtonProgress& progress = {});

}  // namespace ff
