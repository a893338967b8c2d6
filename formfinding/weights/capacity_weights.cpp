#include "formfinding/weights/capacity_weights.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "formfinding/base/error.h"
#include "formfinding/base/format_number.h"
#include "formfinding/base/free_vertex_index.h"
#include "formfinding/weights/reduced_capacity.h"

namespace ff {

void CapacityOptions::validate() const {
  if (!(relative_tolerance > 0)) throw Error("capacity tolerance must be positive");
  if (max_iterations < 1) throw Error("capacity iterations must be at least 1");
}

CapacityResult solveCapacityWeights(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                    const std::vector<bool>& fixed, const Eigen::VectorXd& initial,
                                    const CapacityOptions& options, const NewtonProgress& progress) {
  options.validate();
  const auto start = std::chrono::steady_clock::now();
  const int nv = wt.numVertices();
  if (targets.size() != nv) throw Error("capacity: expected one target per vertex (" + std::to_string(nv) + ")");
  if (!fixed.empty() && static_cast<int>(fixed.size()) != nv) throw Error("capacity: fixed flags must have one entry per vertex");
  if (initial.size() != 0 && initial.size() != nv) throw Error("capacity: initial weights must have one entry per vertex");

  const bool all_free = fixed.empty() || std::none_of(fixed.begin(), fixed.end(), [](bool b) { return b; });
  std::vector<bool> held(nv, false);  // the vertices whose weights the solve keeps
  if (!all_free)
    held = fixed;
  else if (nv > 0)
    held[0] = true;  // gauge: w up to a constant, hold vertex 0 during the solve

  double target_sum = 0;
  int n_targets = 0;
  for (int v = 0; v < nv; ++v)
    if (all_free || !fixed[v]) {
      if (!std::isfinite(targets[v])) throw Error("capacity: target of vertex " + std::to_string(v) + " is not a number");
      target_sum += targets[v];
      ++n_targets;
    }
  if (all_free) {
    const double area = wt.area();
    if (std::abs(target_sum - area) > 1e-9 * area) {
      throw Error("capacity targets sum to " + formatNumber(target_sum, 12) + " but the mesh area is " +
                  formatNumber(area, 12) + ": with every vertex free they must be equal (Theorem 13)");
    }
  }

  const FreeVertexIndex index(held);
  Eigen::VectorXd w0 = initial.size() ? initial : Eigen::VectorXd::Zero(nv);
  ReducedCapacity problem(wt, targets, index, w0, 1.0, options.enforce_dual_metric);
  Eigen::VectorXd x0(index.size());
  for (int r = 0; r < index.size(); ++r) x0[r] = w0[index.vertex_of[r]];

  NewtonOptions newton;
  newton.max_iterations = options.max_iterations;
  const double mean_target = n_targets ? std::abs(target_sum) / n_targets : 1.0;
  newton.gradient_tolerance = options.relative_tolerance * (mean_target > 0 ? mean_target : 1.0);
  NewtonResult nr = minimizeNewton(problem, x0, newton, progress);

  CapacityResult result;
  result.weights = problem.expand(nr.x);
  if (all_free) result.weights.array() -= result.weights.mean();
  result.dual_areas = wt.dualAreas(result.weights);
  for (int v = 0; v < nv; ++v)
    if (all_free || !fixed[v]) {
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
