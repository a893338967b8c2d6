#include "formfinding/weights/capacity_stages.h"

#include <algorithm>
#include <utility>

namespace ff {

namespace {

// Iterations of the direct attempt outside Eq. 8 (Newton converges in 5-7 where it converges).
constexpr int kDirectIterations = 15;

// b after a: iterations summed; the converged one, else the one with the smaller error.
CapacityResult better(CapacityResult a, CapacityResult b) {
  const int iterations = a.iterations + b.iterations, factorizations = a.factorizations + b.factorizations,
            cg_steps = a.cg_steps + b.cg_steps;
  CapacityResult& kept = b.converged || b.max_rel_area_error <= a.max_rel_area_error ? b : a;
  if (!b.converged) kept.message = a.message + "; outside Eq. 8: " + b.message;
  if (!b.converged && &kept == &a) kept.status = b.status;
  kept.iterations = iterations;
  kept.factorizations = factorizations;
  kept.cg_steps = cg_steps;
  return std::move(kept);
}

// The staged solve: inside Eq. 8, then outside (see the header).
StagedCapacity solveInStages(const WeightedTriangulation& wt, const CapacityNewton& newton, const Eigen::VectorXd& w0,
                             const CapacityOptions& options) {
  StagedCapacity out;
  CapacityOptions inside = options;
  if (inside.enforce_dual_metric && !wt.satisfiesDualMetric(w0)) inside.enforce_dual_metric = false;
  out.result = newton(w0, inside);
  if (out.result.converged || out.result.status == NewtonStatus::Cancelled || !inside.enforce_dual_metric)
    return out;
  CapacityOptions outside = inside;
  outside.enforce_dual_metric = false;
  CapacityResult first = out.result;
  CapacityResult second = newton(first.weights, outside);
  if (!second.converged && second.status != NewtonStatus::Cancelled && first.crawled) {
    // The outside stage from the cut-off point failed: crawl on to the boundary, then outside again.
    CapacityOptions slow = inside;
    slow.max_boundary_crawl = 0;
    CapacityResult crawl = newton(first.weights, slow);
    crawl.iterations += first.iterations + second.iterations;
    crawl.factorizations += first.factorizations + second.factorizations;
    crawl.cg_steps += first.cg_steps + second.cg_steps;
    if (crawl.converged || crawl.status == NewtonStatus::Cancelled) {
      out.result = std::move(crawl);
      return out;
    }
    first = std::move(crawl);
    second = newton(first.weights, outside);
  }
  out.outside_dual_metric = !second.converged;
  out.result = better(std::move(first), std::move(second));
  return out;
}

}  // namespace

StagedCapacity solveCapacityAcrossEq8(const WeightedTriangulation& wt, const CapacityNewton& newton,
                                      const Eigen::VectorXd& w0, const CapacityOptions& options) {
  if (!options.enforce_dual_metric) return solveInStages(wt, newton, w0, options);
  CapacityOptions direct_options = options;
  direct_options.enforce_dual_metric = false;
  direct_options.max_iterations = std::min(options.max_iterations, kDirectIterations);
  CapacityResult direct = newton(w0, direct_options);
  // A caller's own limit within the direct attempt's is a limit on the whole solve.
  const bool callers_limit = direct.status == NewtonStatus::MaxIterations && options.max_iterations <= kDirectIterations;
  if (direct.converged || direct.status == NewtonStatus::Cancelled || callers_limit) return {std::move(direct), false};
  StagedCapacity out = solveInStages(wt, newton, w0, options);
  out.result.iterations += direct.iterations;
  out.result.factorizations += direct.factorizations;
  out.result.cg_steps += direct.cg_steps;
  return out;
}

}  // namespace ff
