#include "formfinding/weights/capacity_weights.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "formfinding/weights/capacity_energy.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/laplacian.h"

namespace ff {

void CapacityOptions::validate() const {
  if (!(relative_tolerance > 0)) throw Error("capacity tolerance must be positive");
  if (max_iterations < 1) throw Error("capacity iterations must be at least 1");
}

namespace {

// C restricted to the unknown weights; fixed weights are constants.
class ReducedCapacity : public NewtonProblem {
 public:
  ReducedCapacity(const WeightedTriangulation& wt, const Eigen::VectorXd& targets, const std::vector<int>& unknown,
                  const std::vector<int>& vertex_of, Eigen::VectorXd base, bool enforce)
      : wt_(wt),
        targets_(targets),
        vertex_of_(vertex_of),
        base_(std::move(base)),
        enforce_(enforce),
        assembler_(wt.edges(), unknown) {}

  const Eigen::VectorXd& expand(const Eigen::VectorXd& x) {
    for (size_t r = 0; r < vertex_of_.size(); ++r) base_[vertex_of_[r]] = x[r];
    return base_;
  }
  // Fixed vertices enter C with target 0 (a constant shift of C), which keeps the gradient
  // a* - target on the unknowns.
  double value(const Eigen::VectorXd& x) override { return capacityEnergy(wt_, expand(x), masked_targets_); }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
    g.resize(vertex_of_.size());
    for (size_t r = 0; r < vertex_of_.size(); ++r) g[r] = areas_[vertex_of_[r]] - targets_[vertex_of_[r]];
  }
  void hessian(const Eigen::VectorXd& x, Eigen::SparseMatrix<double>& H) override {
    wt_.dualLengthsAndAreas(expand(x), ls_, areas_);
    assembler_.assemble(ls_.cwiseQuotient(wt_.edgeLengths()), H, 0.5);
  }
  bool inDomain(const Eigen::VectorXd& x) override {
    const Eigen::VectorXd& w = expand(x);
    if (!w.allFinite()) return false;
    return !enforce_ || wt_.satisfiesDualMetric(w);
  }
  void setUnknownFlags(const std::vector<bool>& flags) {
    masked_targets_ = targets_;
    for (int v = 0; v < wt_.numVertices(); ++v)
      if (!flags[v]) masked_targets_[v] = 0;
  }

 private:
  const WeightedTriangulation& wt_;
  const Eigen::VectorXd& targets_;
  const std::vector<int>& vertex_of_;
  Eigen::VectorXd base_;
  bool enforce_;
  LaplacianAssembler assembler_;
  Eigen::VectorXd masked_targets_;
  Eigen::VectorXd ls_, areas_;
};

}  // namespace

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
  std::vector<bool> unknown_flag(nv, true);
  if (!all_free)
    for (int v = 0; v < nv; ++v) unknown_flag[v] = !fixed[v];
  else if (nv > 0)
    unknown_flag[0] = false;  // gauge: w up to a constant, hold vertex 0 during the solve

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
      std::ostringstream msg;
      msg.precision(12);
      msg << "capacity targets sum to " << target_sum << " but the mesh area is " << area
          << ": with every vertex free they must be equal (Theorem 13)";
      throw Error(msg.str());
    }
  }

  std::vector<int> unknown_index(nv, -1), vertex_of;
  for (int v = 0; v < nv; ++v)
    if (unknown_flag[v]) {
      unknown_index[v] = static_cast<int>(vertex_of.size());
      vertex_of.push_back(v);
    }
  Eigen::VectorXd w0 = initial.size() ? initial : Eigen::VectorXd::Zero(nv);
  ReducedCapacity problem(wt, targets, unknown_index, vertex_of, w0, options.enforce_dual_metric);
  problem.setUnknownFlags(unknown_flag);
  Eigen::VectorXd x0(vertex_of.size());
  for (size_t r = 0; r < vertex_of.size(); ++r) x0[r] = w0[vertex_of[r]];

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
