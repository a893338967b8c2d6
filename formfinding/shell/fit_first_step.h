#pragma once
// The convex first step of a fit to a target (issue 15, shell_fit.h): the weights and stress scale
// that best balance the target heights zbar themselves, with every dual length >= 0.
//
// At fixed heights, Delta^w zbar = A w + g0 is affine in the free weights w (A = G_F J_F, g0 =
// G_F l*(0): shell_equilibrium_weights.h's ShellEquilibriumSystem). Two cases:
//   1. the exact weights: A w = rho_F / s has the solutions w = w0 + (1/s) w1 for every s; when
//      some s makes every dual length >= 0 (solveShellEquilibriumWeights without its QP finds the
//      s maximising min l*), the target itself is self-supporting and those weights are taken
//      (residual at round-off);
//   2. otherwise the least squares in (u = s w, s), where s Delta^w zbar = A u + s g0 is linear:
//        min 1/2 |(A u + s g0 - rho_F) / max rho|^2   s.t.   s l*_e(0) + (J_F u)_e >= 0  (= s l*_e(w)),
//                                                          s > 0,
//      over the edges e with a free endpoint: a convex QP, solved by the primal-dual interior point
//      of solver/inequality_least_squares.h (one CHOLMOD factorisation per iteration; the s column,
//      dense in M and K, is ordered last by CHOLMOD), in the scaled coordinates
//      x = (u / (s0 ell^2), s / s0), s0 the starting scale and ell the mean plan edge length, with
//      s / s0 >= 1e-8 as one more row. (In (w, t = 1/s) the same residual, |A w + g0 - t rho|, has
//      the degenerate minimum t -> 0, l* -> 0: the (u, s) form does not.)
// Sizes: shell #V (3D, plan = x, y, z = zbar with the support heights), support #V, loads #V.
// Units: weights length^2, s force/length. Failure behaviour: bad sizes, no support / free vertex
// throw ff::Error (ShellEquilibriumSystem); a singular A skips case 1; a failure of the QP is reported
// (status, success = false) with its last finite iterate, never thrown.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "solver/ipopt_problem.h"

namespace ff {

struct FitFirstStep {
  Eigen::VectorXd weights;            // #V, 0 at supports
  double stress_scale = 1;            // s
  bool target_self_supporting = false;  // case 1
  double target_residual = 0;         // max_free |s (Delta^w zbar)_i - rho_i| / max rho of these weights
  int exact_tension_edges = 0;        // tension edges of case 1's best exact weights (-1: A singular,
                                      // e.g. a flat part of the target, so no exact weights)
  bool success = true;                // false: the QP did not converge (weights: its last iterate)
  // The QP's end, when it ran, in Ipopt's words: SolveSucceeded, MaximumIterationsExceeded,
  // MaximumCpuTimeExceeded, UserRequestedStop (progress returned false), ErrorInStepComputation
  // (the Newton matrix could not be factorised), SearchDirectionBecomesTooSmall (stalled).
  std::optional<IpoptStatus> status;
  int iterations = 0;                 // the QP's interior-point iterations (0 in case 1)
  double seconds = 0;
};

class ShellEquilibriumSystem;

// Case 2's QP as data: min 1/2 |M x - c|^2 s.t. K x >= b (solver/inequality_least_squares.h), x = (u /
// (s0 weight_scale), s / s0) with weight_scale = ell^2; M #free x #free+1, K (#constrained edges + 1)
// x #free+1 (the last row: s / s0 >= 1e-8), x0 = (0, 1) the w = 0 start. For tests and benches.
struct FitFirstStepQP {
  Eigen::SparseMatrix<double> M, K;
  Eigen::VectorXd c, b, x0;
  double weight_scale = 1;
};
FitFirstStepQP fitFirstStepQP(const ShellEquilibriumSystem& sys, const Eigen::VectorXd& rho_free, double s0);

// s_start: a positive starting stress scale (e.g. the w = 0 shell's for the target's rise);
// tolerance: case 1 needs its residual <= tolerance. ipopt: of its fields only tolerance (the QP's
// relative tolerance), constraint_violation (its absolute primal one), max_iterations and
// max_seconds are read (the name stays for the callers). progress: called at the start and after
// every QP iteration (value = its objective); false stops the QP (status UserRequestedStop).
FitFirstStep fitFirstStep(const TriMesh& shell, const std::vector<bool>& support, const Eigen::VectorXd& loads,
                          double s_start, double tolerance, const IpoptOptions& ipopt = {},
                          const IpoptProgress& progress = {});

}  // namespace ff
