#include "formfinding/weights/space_capacity.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/base/stopwatch.h"
#include "formfinding/weights/capacity_energy.h"

namespace ff {

SpaceCapacity::SpaceCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const WeightSpace& space,
                             double scale, bool enforce_dual_metric)
    : wt_(wt),
      space_(space),
      scale_(scale),
      enforce_(enforce_dual_metric),
      targets_(targets),
      assembler_(wt.edges(), space) {
  if (targets.size() != wt.numVertices() || space.numVertices() != wt.numVertices())
    throw Error("space capacity: targets and weight space need one entry per vertex (" +
                std::to_string(wt.numVertices()) + ")");
  std::vector<bool> has_row, own;
  space.vertexRoles(has_row, own);
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!has_row[v]) targets_[v] = 0;
}

const Eigen::VectorXd& SpaceCapacity::expand(const Eigen::VectorXd& x) {
  w_ = space_.offset + scale_ * (space_.basis * x);
  return w_;
}

double SpaceCapacity::value(const Eigen::VectorXd& x) { return capacityEnergy(wt_, expand(x), targets_) / (scale_ * scale_); }

void SpaceCapacity::gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) {
  wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
  g = space_.basis.transpose() * (areas_ - targets_) / scale_;
}

void SpaceCapacity::hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) {
  wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
  assembler_.assemble(ls_.cwiseQuotient(wt_.edgeLengths()), H, 0.5);
}

bool SpaceCapacity::inDomain(const Eigen::VectorXd& x) {
  const Eigen::VectorXd& w = expand(x);
  if (!w.allFinite()) return false;
  return !enforce_ || wt_.satisfiesDualMetric(w);
}

double capacityGradientTolerance(const Eigen::VectorXd& targets, const std::vector<bool>& counted,
                                 const CapacityOptions& options, double* sum) {
  if (counted.size() != static_cast<size_t>(targets.size()))
    throw Error("capacity: expected one target per vertex (" + std::to_string(counted.size()) + ")");
  double target_sum = 0;
  int n_targets = 0;
  for (int v = 0; v < static_cast<int>(counted.size()); ++v)
    if (counted[v]) {
      if (!std::isfinite(targets[v])) throw Error("capacity: target of vertex " + std::to_string(v) + " is not a number");
      target_sum += targets[v];
      ++n_targets;
    }
  if (sum) *sum = target_sum;
  const double mean_target = n_targets ? std::abs(target_sum) / n_targets : 1.0;
  return options.relative_tolerance * (mean_target > 0 ? mean_target : 1.0);
}

CapacityResult minimizeCapacityInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                       const WeightSpace& space, const Eigen::VectorXd& x0, double gradient_tolerance,
                                       const std::vector<bool>& judged, bool zero_mean, const CapacityOptions& options,
                                       const NewtonProgress& progress) {
  const Stopwatch stopwatch;
  SpaceCapacity problem(wt, targets, space, 1.0, options.enforce_dual_metric);
  NewtonOptions newton;
  newton.max_iterations = options.max_iterations;
  newton.gradient_tolerance = gradient_tolerance;
  newton.roundoff_gradient = options.roundoff_factor * gradient_tolerance;
  newton.max_boundary_crawl = options.max_boundary_crawl;
  newton.reuse_factor = options.reuse_factor;
  newton.factor = options.factor;
  // Progress and result report the tested quantity on the tolerance's scale: |grad|_inf / mean target.
  const double scale = gradient_tolerance / options.relative_tolerance;
  NewtonProgress relative;
  if (progress)
    relative = [&](const NewtonIterate& it) { return progress({it.iteration, it.value, it.gradient_norm / scale, it.step}); };
  const NewtonResult nr = minimizeNewton(problem, x0, newton, relative);

  CapacityResult result;
  result.weights = problem.expand(nr.x);
  if (zero_mean) result.weights.array() -= result.weights.mean();
  result.dual_areas = wt.dualAreas(result.weights);
  for (int v = 0; v < wt.numVertices(); ++v)
    if (judged[v]) {
      const double err = std::abs(result.dual_areas[v] - targets[v]);
      result.max_abs_area_error = std::max(result.max_abs_area_error, err);
      result.max_rel_area_error = std::max(result.max_rel_area_error, err / std::max(std::abs(targets[v]), 1e-300));
    }
  result.iterations = nr.iterations;
  result.factorizations = nr.factorizations;
  result.cg_steps = nr.cg_steps;
  result.error = nr.gradient_norm / scale;
  result.at_roundoff = nr.at_roundoff;
  result.crawled = nr.crawled;
  result.status = nr.status;
  result.converged = nr.converged();
  result.message = nr.message;
  result.seconds = stopwatch.seconds();
  return result;
}

CapacityResult solveCapacityInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const WeightSpace& space, const Eigen::VectorXd& x0, const CapacityOptions& options,
                                    const NewtonProgress& progress) {
  options.validate();
  if (x0.size() != space.numUnknowns())
    throw Error("capacity: " + std::to_string(x0.size()) + " start coordinates for a space of " +
                std::to_string(space.numUnknowns()));
  std::vector<bool> has_row, own;
  space.vertexRoles(has_row, own);
  const double tolerance = capacityGradientTolerance(targets, has_row, options);
  return minimizeCapacityInSpace(wt, targets, space, x0, tolerance, own, false, options, progress);
}

}  // namespace ff
