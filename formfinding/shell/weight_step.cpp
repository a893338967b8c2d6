#include "formfinding/shell/weight_step.h"

#include <utility>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/capacity_stages.h"
#include "formfinding/weights/edge_flips.h"
#include "formfinding/weights/space_capacity.h"

namespace ff {

namespace {

[[noreturn]] void cancelled() { throw Error("solve cancelled by the user"); }

// Newton on C from w0: over the free weights, or over the closure's space when the plan has free
// chains.
CapacityResult capacityNewton(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                              const std::vector<bool>& support, const ChainClosure* closure, const Eigen::VectorXd& w0,
                              const CapacityOptions& options, const NewtonProgress& progress) {
  if (closure && closure->hasChains())
    return solveCapacityInSpace(wt, targets, closure->space, closure->space.coordinates(w0), options, progress);
  return solveCapacityWeights(wt, targets, support, w0, options, progress);
}

// Newton on C, held inside Eq. 8 and continued outside it when that does not converge
// (capacity_stages.h). outside_dual_metric: set when both stages ran and neither converged.
CapacityResult newtonOnC(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                         const std::vector<bool>& support, const ChainClosure* closure, const Eigen::VectorXd& w0,
                         const CapacityOptions& options, const SolveCallback& progress, bool& outside_dual_metric) {
  NewtonProgress np;
  if (progress)
    np = [&](const NewtonIterate& it) { return progress({SolveStage::Weights, it.iteration, it.gradient_norm}); };
  const CapacityNewton newton = [&](const Eigen::VectorXd& start, const CapacityOptions& o) {
    return capacityNewton(wt, targets, support, closure, start, o, np);
  };
  StagedCapacity staged = solveCapacityAcrossEq8(wt, newton, w0, options);
  if (staged.result.status == NewtonStatus::Cancelled) cancelled();
  outside_dual_metric = staged.outside_dual_metric;
  return std::move(staged.result);
}

// The failure of a Newton on C that did not converge (plain, or inside flip round `flip_round`).
WeightFailure newtonFailure(const CapacityResult& cr, const WeightedTriangulation& wt, bool outside_dual_metric,
                            int flip_round) {
  WeightFailure f;
  f.kind = cr.status == NewtonStatus::MaxIterations ? SolveFailure::IterationLimit : SolveFailure::LineSearch;
  f.flip_round = flip_round;
  f.newton_status = cr.status;
  f.newton_iterations = cr.iterations;
  f.outside_dual_metric = outside_dual_metric;
  f.dual_metric_lost = !wt.satisfiesDualMetric(cr.weights);
  f.capacity_error = cr.max_rel_area_error;
  return f;
}

// With free chains: the closure's dual lengths at coordinates u and the chain weights made
// consistent with the dual points (ChainClosure::consistentWeights), for the lift and figures.
void closeChains(const TriMesh& plan, const ChainClosure& closure, const Eigen::VectorXd& u, WeightStep& step) {
  step.closure_lengths = closure.ghost(u);
  step.weights = closure.consistentWeights(plan, step.weights, u);
}

}  // namespace

Eigen::VectorXd capacityTargets(const Eigen::VectorXd& loads, const std::vector<bool>& support, double H) {
  Eigen::VectorXd targets = Eigen::VectorXd::Zero(loads.size());
  for (Eigen::Index v = 0; v < loads.size(); ++v)
    if (!support[v]) targets[v] = loads[v] / H;
  return targets;
}

WeightStep solveWeightsNewton(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                              const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                              const WeightOptions& options, const SolveCallback& progress) {
  const WeightedTriangulation wt(plan);
  bool outside = false;
  CapacityResult cr = newtonOnC(wt, targets, support, &closure, start_weights, options.capacity, progress, outside);
  WeightStep step;
  if (!cr.converged) step.failure = newtonFailure(cr, wt, outside, 0);
  step.weights = std::move(cr.weights);
  if (closure.hasChains()) closeChains(plan, closure, closure.space.coordinates(step.weights), step);
  step.iterations = cr.iterations;
  return step;
}

WeightStep solveWeightsIpopt(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                             const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                             const WeightOptions& options, const SolveCallback& progress) {
  const WeightedTriangulation wt(plan);
  CompressionIpoptOptions io;
  io.dual_metric = options.ipopt_dual_metric;
  io.ipopt = options.ipopt;
  IpoptProgress ip;
  if (progress)
    ip = [&](const IpoptIterate& it) { return progress({SolveStage::Ipopt, it.iteration, it.dual_infeasibility}); };
  // Plain Newton first (cheap): its weights start Ipopt and predict the active constraints.
  Eigen::VectorXd start = start_weights;
  int newton_iterations = 0;
  {
    bool outside = false;
    CapacityResult cr = newtonOnC(wt, targets, support, &closure, start_weights, options.capacity, progress, outside);
    newton_iterations = cr.iterations;
    if (cr.converged) start = std::move(cr.weights);
  }
  // With free chains: C over the closure's space, l* closed at the chains' dual points.
  CompressionIpoptResult ir =
      closure.hasChains()
          ? solveCompressionIpoptInSpace(wt, targets, closure.space, {closure.ghost_offset, closure.ghost_jacobian},
                                         closure.space.coordinates(start), io, ip)
          : solveCompressionIpopt(wt, targets, support, {}, start, io, ip);
  if (ir.failure == CompressionIpoptFailure::Cancelled) cancelled();
  WeightStep step;
  if (!ir.success) {
    // A limit is the cause only when Ipopt itself failed (compression_ipopt.h names other causes).
    const bool limit = ir.failure == CompressionIpoptFailure::IpoptFailed &&
                       (ir.status == IpoptStatus::MaximumIterationsExceeded ||
                        ir.status == IpoptStatus::MaximumCpuTimeExceeded);
    step.failure.kind = limit ? SolveFailure::IterationLimit : SolveFailure::Ipopt;
    step.failure.ipopt_failure = ir.failure;
    step.failure.ipopt_message = std::move(ir.message);
  }
  step.weights = std::move(ir.weights);  // the last iterate on failure
  if (closure.hasChains()) closeChains(plan, closure, ir.coordinates, step);
  step.iterations = ir.iterations;
  step.newton_iterations = newton_iterations;
  step.ipopt_status = ir.status;
  step.ipopt_rounds = ir.rounds;
  step.ipopt_working_set = ir.working_set;
  step.ipopt_active_constraints = ir.active_constraints;
  return step;
}

WeightStep solveWeightsFlips(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                             const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                             const WeightOptions& options, const SolveCallback& progress) {
  EdgeFlipOptions fo;
  fo.capacity = options.capacity;
  fo.max_rounds = options.max_flip_rounds;
  EdgeFlipCallback cb;
  if (progress)
    cb = [&](const EdgeFlipProgress& p) { return progress({SolveStage::Flips, p.round, p.capacity_error}); };
  EdgeFlipResult fr = solveWithEdgeFlips(plan, targets, support, start_weights, fo, cb, &closure);
  if (fr.cancelled) cancelled();
  WeightStep step;
  if (!fr.newton_converged) step.failure = newtonFailure(fr.capacity, WeightedTriangulation(fr.mesh), false, fr.rounds);
  step.flipped = std::move(fr.mesh);
  step.weights = std::move(fr.weights);
  if (closure.hasChains()) closeChains(*step.flipped, closure, closure.space.coordinates(step.weights), step);
  step.iterations = fr.newton_iterations;
  step.flips = fr.flips;
  step.flip_rounds = fr.rounds;
  if (!fr.compression_only) step.tension_message = std::move(fr.message);
  return step;
}

WeightStep solveWeights(CompressionMethod method, const TriMesh& plan, const Eigen::VectorXd& targets,
                        const std::vector<bool>& support, const ChainClosure& closure,
                        const Eigen::VectorXd& start_weights, const WeightOptions& options,
                        const SolveCallback& progress) {
  switch (method) {
    case CompressionMethod::Newton:
      return solveWeightsNewton(plan, targets, support, closure, start_weights, options, progress);
    case CompressionMethod::Ipopt:
      return solveWeightsIpopt(plan, targets, support, closure, start_weights, options, progress);
    case CompressionMethod::Flips:
      return solveWeightsFlips(plan, targets, support, closure, start_weights, options, progress);
  }
  throw Error("unknown compression method");
}

}  // namespace ff
