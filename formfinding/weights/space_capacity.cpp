#include "formfinding/weights/space_capacity.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/weights/capacity_energy.h"

namespace ff {

namespace {

// #V: whether the space gives the vertex a row (it is not held) / a column of its own.
void rowsAndOwnColumns(const WeightSpace& space, std::vector<bool>& has_row, std::vector<bool>& own_column) {
  const int nv = space.numVertices();
  std::vector<int> row_entries(nv, 0), column_of(nv, -1), column_entries(space.numUnknowns(), 0);
  for (int c = 0; c < space.basis.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(space.basis, c); it; ++it) {
      if (it.value() == 0) continue;
      ++row_entries[it.row()];
      ++column_entries[c];
      column_of[it.row()] = c;
    }
  has_row.assign(nv, false);
  own_column.assign(nv, false);
  for (int v = 0; v < nv; ++v) {
    has_row[v] = row_entries[v] > 0;
    own_column[v] = row_entries[v] == 1 && column_entries[column_of[v]] == 1;
  }
}

}  // namespace

SpaceCapacity::SpaceCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const WeightSpace& space,
                             double scale, bool enforce_dual_metric)
    : wt_(wt), space_(space), scale_(scale), enforce_(enforce_dual_metric), targets_(targets) {
  if (targets.size() != wt.numVertices() || space.numVertices() != wt.numVertices())
    throw Error("space capacity: targets and weight space need one entry per vertex (" +
                std::to_string(wt.numVertices()) + ")");
  std::vector<bool> has_row, own;
  rowsAndOwnColumns(space, has_row, own);
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!has_row[v]) targets_[v] = 0;
  // Every edge with weight 1 gives the union of all patterns B^T L B can take.
  std::vector<Eigen::Triplet<double>> ones;
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    for (const auto& [a, b] : {std::pair{i, i}, {j, j}, {i, j}, {j, i}}) ones.emplace_back(a, b, 1.0);
  }
  Eigen::SparseMatrix<double> L(wt.numVertices(), wt.numVertices());
  L.setFromTriplets(ones.begin(), ones.end());
  pattern_ = (space.basis.transpose() * L * space.basis).pruned();
  pattern_ *= 0.0;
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
  const Eigen::SparseMatrix<double> L = wt_.laplacian(expand(x));
  H = pattern_ + 0.5 * (space_.basis.transpose() * L * space_.basis);
}

bool SpaceCapacity::inDomain(const Eigen::VectorXd& x) {
  const Eigen::VectorXd& w = expand(x);
  if (!w.allFinite()) return false;
  return !enforce_ || wt_.satisfiesDualMetric(w);
}

CapacityResult solveCapacityInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const WeightSpace& space, const Eigen::VectorXd& x0, const CapacityOptions& options,
                                    const NewtonProgress& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const int nv = wt.numVertices();
  if (x0.size() != space.numUnknowns())
    throw Error("capacity: " + std::to_string(x0.size()) + " start coordinates for a space of " +
                std::to_string(space.numUnknowns()));
  std::vector<bool> has_row, own;
  rowsAndOwnColumns(space, has_row, own);
  double target_sum = 0;
  int n_targets = 0;
  for (int v = 0; v < nv; ++v)
    if (has_row[v]) {
      if (!std::isfinite(targets[v])) throw Error("capacity: target of vertex " + std::to_string(v) + " is not a number");
      target_sum += targets[v];
      ++n_targets;
    }
  SpaceCapacity problem(wt, targets, space, 1.0, options.enforce_dual_metric);
  NewtonOptions newton;
  newton.max_iterations = options.max_iterations;
  const double mean_target = n_targets ? std::abs(target_sum) / n_targets : 1.0;
  newton.gradient_tolerance = options.relative_tolerance * (mean_target > 0 ? mean_target : 1.0);
  const NewtonResult nr = minimizeNewton(problem, x0, newton, progress);

  CapacityResult result;
  result.weights = problem.expand(nr.x);
  result.dual_areas = wt.dualAreas(result.weights);
  for (int v = 0; v < nv; ++v)
    if (own[v]) {
      const double err = std::abs(result.dual_areas[v] - targets[v]);
      result.max_abs_area_error = std::max(result.max_abs_area_error, err);
      result.max_rel_area_error = std::max(result.max_rel_area_error, err / std::max(std::abs(targets[v]), 1e-300));
    }
  result.iterations = nr.iterations;
  result.status = nr.status;
  result.converged = nr.converged();
  result.message = nr.message;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ff
