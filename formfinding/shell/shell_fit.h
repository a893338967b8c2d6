#pragma once
// The self-supporting shell nearest to a target surface (issue 15; Vouga et al. 2012's problem,
// solved in weighted triangulations, de Goes et al. 2014 §6.1): the unknowns are the free vertices'
// weights w and the stress scale s (q = s star); the heights are ALWAYS the exact lift
// Delta^w z = rho / s at free vertices, z_b = the project's support height at supports (Eq. 25),
// never the target's. With free support heights (FitProblem::free_support_heights, "fit":
// {"supports": "free_heights"}) the support heights z_B are unknowns too: they start at the target's
// heights there, and f below also sums the supports' deviations. Two steps:
//
//   1. first step (convex, fit_first_step.h): for the target heights zbar, Delta^w zbar is affine
//      in w, so the weights and s that best balance zbar, min |s Delta^w zbar - rho|^2 on the free
//      vertices s.t. l*_e(w) >= 0 (every edge with a free endpoint), are a convex QP in (u = s w, s)
//      (exact weights when the target itself is self-supporting). Then the exact lift of those
//      weights.
//   2. refinement: min f = 1/2 sum_i a_i (z_i - zbar_i)^2 of the exact lift over the force
//      densities q = s l*(w) / l >= 0 (every edge with a free endpoint), by Gauss-Newton steps on a
//      log barrier (fit_refinement.h; FitRefineMethod for the plans where it cannot start), started
//      from step 1, or from the w = 0 shell with the target's rise when that one is
//      compression-only and nearer the target (f smaller).
// The result is the better of the two lifted shells by f (FitResult::refined_kept says which).
// With self weight the loads follow the fitted shell: loads = given + self weight of the fitted
// surface (for the first fit the target surface's), fitted again, each later fit refining the last
// one's weights (no step 1: one local minimum throughout), until the heights settle
// (self_weight.h's heightChange) or, for a target that is not self-supporting (the refinement fixes
// its heights only to ~1e-5 at a flat optimum), until the RMS deviation changes by <= 1e-6 relative
// from one fit to the next; then the fitted weights are lifted again under the self weight of their
// own surface (Anderson-accelerated, solver/anderson_acceleration.h) until the heights settle, so the
// result's loads are those of its own surface. self_weight_iterations counts the fits; the step-1
// figures are the first fit's.
//
// Deviation figures: d_i = z_i - zbar_i at every vertex; max |d|, and RMS = sqrt(sum a_i d_i^2 /
// sum a_i) (a_i: vertexAreaShares); relative figures divide by the plan's diameter (the largest
// distance between two plan vertices). target_self_supporting: the target itself is balanced by
// compression-only weights (step 1's figures: equilibrium residual of the target under those
// weights <= options.target_tolerance, no tension edge).
//
// Scope: supports fixed (heights as the project gives them) or free heights.
// Free edges (boundary vertices that are not supports: vaults on corners, open arches, oculi;
// free_chains.h): the chains are closed as in the solve, and the unknowns are the coordinates of
// their weight space counted from a compression-only solve of the plan (method ipopt, H auto, the
// given loads; fit_deviation.h), so every iterate keeps the chains' cells closed: their vertices are
// in horizontal and vertical equilibrium with no reaction, lifted and fitted like interior ones, and
// the chains' edges join the compression rows. Step 1 (vertex weights, fit_first_step.h) does not
// run; instead the target's own exact weights in that space are tried (the least squares of its
// equilibrium over (u, t): taken when its residual is <= target_tolerance and no member is in
// tension, i.e. the target is self-supporting, and then final), else the refinement starts from
// the solve with the target's rise (refine_from_zero_weights true). target_residual is then the
// target's residual under the fitted network, and target_tension_edges -1. A chain that cannot be
// closed (straight, crossing, bulging outward) throws the solve's ff::ChainError with its fix; a plan
// whose solve is not compression-only throws ff::Error naming what the solve reported.
// Units: as the solve (shell_problem.h): lengths, loads force, s force/length.
// Progress and cancel: progress (optional) is called per interior-point iteration of step 1 and per
// iteration of step 2 (FitProgress); false stops the fit there: FitResult::cancelled, converged false,
// and only `message`, `cancelled` and `seconds` are meaningful (write nothing).
// Failure behaviour: bad input (sizes, a target height that is not finite, no free vertex, free
// boundary vertices, bad loads) throws ff::Error (one line). A refinement that stops before its
// tolerance keeps the better of its last iterate and step 1 and says so in `message`; the
// result is judged by `converged` (residual <= equilibrium_tolerance, no tension edge, self weight
// settled), never thrown.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>

#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_problem.h"
#include "solver/ipopt_problem.h"

namespace ff {

// How step 2 ran: Gauss-Newton steps on a log barrier (fit_refinement.h; on plans with cocircular
// neighbours or non-Delaunay edges from an interior start that opens those dual lengths first), or,
// on plans where no such opening is found (refineFitApplies false), Ipopt with a limited-memory
// Hessian on f(w, t) with the adjoint gradient (fit_deviation.h), which the barrier beats on every
// plan where both apply (bench/README.md, "Fit to a target").
enum class FitRefineMethod { GaussNewtonBarrier, IpoptLimitedMemory };
const char* toString(FitRefineMethod m);  // "gauss-newton barrier", "ipopt limited-memory"

enum class FitStage {
  FirstStep,   // an iteration of step 1's QP (fit_first_step.h); error = its objective 1/2 |(s Delta^w zbar - rho) / max rho|^2
  Refinement   // an iteration of step 2; error = the RMS deviation of the iterate's lifted shell (length)
};
const char* toString(FitStage s);  // "first step", "refinement"

struct FitProgress {
  FitStage stage;
  int iteration;
  double error;  // stage-dependent, see FitStage
};
using FitCallback = std::function<bool(const FitProgress&)>;  // false: cancel (FitResult::cancelled)

struct FitProblem {
  ShellProblem shell;       // plan, loads, supports, support heights, self weight (H, rise, method unused)
  Eigen::VectorXd target;   // #V target heights zbar (finite)
  bool free_support_heights = false;  // z_B fitted too (shell.support_height then unused)
};

struct FitOptions {
  bool refine = true;                   // run step 2
  int max_refine_iterations = 300;      // Gauss-Newton steps of step 2
  // step 2's method; unset: the barrier where refineFitApplies (fit_refinement.h), else limited memory.
  // GaussNewtonBarrier on a plan where it does not apply throws ff::Error (fit_refinement.h).
  std::optional<FitRefineMethod> refine_method;
  double refine_tolerance = 1e-9;       // step 2 ends at barrier parameter x rows <= this (f scaled
                                        // to 1 at its start)
  double equilibrium_tolerance = 1e-12; // converged needs the result's equilibrium residual <= this
  double target_tolerance = 1e-10;      // target_self_supporting: its residual under step 1's weights
  double self_weight_tolerance = 1e-10; // heights settled: max |dz| <= tol * max |z - z_min|
  int max_self_weight_iterations = 50;  // fits around the self weight, and lifts of the last one
  void validate() const;                // throws ff::Error naming the bad option
};

// Deviation of one lifted shell from the target.
struct FitDeviationFigures {
  double max_abs = 0, rms = 0;          // length
  double objective = 0;                 // f = 1/2 sum a_i d_i^2
  int iterations = 0;                   // Ipopt iterations (step 1), Gauss-Newton steps (step 2)
  double seconds = 0;
  int tension_edges = 0;
};

struct FitResult {
  SelfSupportingResult shell;           // the fitted shell's figures (method "ipopt", H = 0)
  Eigen::VectorXd target;               // #V zbar
  Eigen::VectorXd deviation;            // #V z - zbar
  double diameter = 0;                  // of the plan
  double max_deviation = 0, rms_deviation = 0;  // of the result (length)
  double support_max_deviation = 0;     // max |z_b - zbar_b| over the supports (length)
  FitDeviationFigures first_step, refined;      // refined: all zero when not run
  bool refined_kept = false;            // the result is step 2's
  bool refine_from_zero_weights = false;  // step 2 started from the w = 0 shell with the target's rise
                                        // (it lifted nearer the target than step 1, compression-only)
  std::optional<FitRefineMethod> refine_method;  // step 2's (unset: not run)
  std::optional<bool> refine_converged;  // step 2 reached its tolerance (unset: not run)
  std::optional<IpoptStatus> refine_status;  // step 2's Ipopt status (IpoptLimitedMemory only)
  bool target_self_supporting = false;
  double target_residual = 0;           // step 1's residual of the target (equilibrium_residual measure)
  int target_tension_edges = 0;         // tension edges of the target's exact (LU) weights
  int self_weight_iterations = 0;       // 0 without self weight
  bool converged = false;
  bool cancelled = false;               // progress returned false (see the header)
  std::string message;                  // one line: summary, or why not converged
  double seconds = 0;
};

// The plan's diameter: the largest distance between two boundary vertices (the hull's vertices are
// boundary vertices, so this is the largest distance between any two vertices).
double planDiameter(const TriMesh& plan);

FitResult fitShell(const FitProblem& problem, const FitOptions& options = {}, const FitCallback& progress = {});

}  // namespace ff
