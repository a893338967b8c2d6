#pragma once
// The weight step of a self-supporting solve (de Goes et al. 2014, §6.1, step 1): weights w whose
// dual cells have the target areas a*_i at the free vertices, the supports held at w = 0.
//
//   newton: Newton on C (capacity_weights.h), held inside Eq. 8 and, when that stalls or crawls
//           to the iteration limit, continued outside it; no dual-length control;
//   ipopt:  plain Newton first (its weights start Ipopt and predict the active constraints), then
//           C under l* >= 0 (compression_ipopt.h; Eq. 8 as constraints when asked);
//   flips:  Newton alternating with flips of edges whose l* < 0 (edge_flips.h).
//
// Input: the plan (planar, #V vertices), the targets (#V, used at free vertices: capacityTargets),
// the support flags (#V), the closure of its free chains (free_chains.h: closeFreeChains; no chain
// when every boundary vertex is a support) and start weights (#V, 0 at supports). With free chains
// the weights stay in the closure's space for every method: ipopt constrains the closed dual
// lengths (compression_ipopt.h: solveCompressionIpoptInSpace), flips never flip a chain edge (a
// boundary edge; edge_flips.h). Output: the weights and the
// solver's figures. A solver that fails does not throw: the step holds its best iterate (Newton:
// smallest capacity error; Ipopt: its last iterate) and a WeightFailure of values, which
// weight_failure.h words with its fix. Throws ff::Error("solve cancelled by the user") when the
// progress callback returns false, and ff::Error for bad arguments.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/shell_problem.h"
#include "formfinding/shell/solve_failure.h"
#include "formfinding/shell/solve_progress.h"
#include "formfinding/weights/capacity_weights.h"
#include "formfinding/weights/compression_ipopt.h"
#include "formfinding/weights/free_chains.h"
#include "solver/ipopt_problem.h"
#include "solver/newton.h"

namespace ff {

struct WeightOptions {
  CapacityOptions capacity;         // Newton on C (tolerance, iterations, Eq. 8 line search)
  IpoptOptions ipopt;               // method ipopt
  bool ipopt_dual_metric = false;   // method ipopt: Eq. 8 as constraints
  int max_flip_rounds = 100;        // method flips
};

// Why a weight solver failed, as values (kind None: it did not).
struct WeightFailure {
  SolveFailure kind = SolveFailure::None;  // IterationLimit, LineSearch (Newton on C) or Ipopt
  // Newton on C (methods newton and flips)
  int flip_round = 0;                      // flips: the round whose Newton failed (0: method newton)
  NewtonStatus newton_status = NewtonStatus::Converged;
  int newton_iterations = 0;               // of the failed Newton (both stages)
  bool outside_dual_metric = false;        // held inside Eq. 8, then continued outside it: failed in both
  bool dual_metric_lost = false;           // the best iterate lies outside Eq. 8
  double capacity_error = 0;               // max_free |a* - target| / target of the best iterate
  // Ipopt
  CompressionIpoptFailure ipopt_failure = CompressionIpoptFailure::None;
  std::string ipopt_message;               // CompressionIpoptResult::message
};

struct WeightStep {
  std::optional<TriMesh> flipped;  // the flipped plan (method flips); empty: the plan itself
  Eigen::VectorXd weights;         // #V, 0 at supports; a failed solver's best iterate
  int iterations = 0;              // Newton steps (flips: summed over rounds) or Ipopt iterations
  int flips = 0;
  int flip_rounds = 0;
  int newton_iterations = 0;       // ipopt: the plain Newton steps that gave its start point
  int ipopt_rounds = 0;            // ipopt: working-set rounds (Ipopt solves)
  int ipopt_working_set = 0;       // ipopt: edges whose l* >= 0 constraints Ipopt saw
  int ipopt_active_constraints = 0;  // ipopt: of those, at their bound
  std::optional<IpoptStatus> ipopt_status;  // method ipopt
  std::string tension_message;     // flips: why tension edges are left ("" when compression-only)
  // #E of the (flipped) plan, or empty without free chains: the dual length the chains' closure adds to the
  // plan's (ChainClosure::ghost at the weights' coordinates). Stars are (l* + this) / l.
  Eigen::VectorXd closure_lengths;
  WeightFailure failure;
  bool failed() const { return failure.kind != SolveFailure::None; }
};

// The capacity targets of loads at H: loads_i / H at free vertices, 0 at supports (#V).
Eigen::VectorXd capacityTargets(const Eigen::VectorXd& loads, const std::vector<bool>& support, double H);

// One weight step by `method` (dispatches to the three below).
WeightStep solveWeights(CompressionMethod method, const TriMesh& plan, const Eigen::VectorXd& targets,
                        const std::vector<bool>& support, const ChainClosure& closure,
                        const Eigen::VectorXd& start_weights, const WeightOptions& options,
                        const SolveCallback& progress = {});
WeightStep solveWeightsNewton(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                              const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                              const WeightOptions& options, const SolveCallback& progress = {});
WeightStep solveWeightsIpopt(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                             const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                             const WeightOptions& options, const SolveCallback& progress = {});
// Starts from the plan's own triangulation with start_weights.
WeightStep solveWeightsFlips(const TriMesh& plan, const Eigen::VectorXd& targets, const std::vector<bool>& support,
                             const ChainClosure& closure, const Eigen::VectorXd& start_weights,
                             const WeightOptions& options, const SolveCallback& progress = {});

}  // namespace ff
