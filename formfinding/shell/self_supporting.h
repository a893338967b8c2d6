#pragma once
// Self-supporting shells from a plan and vertex loads (de Goes et al. 2014, §6.1):
//
//   1. capacity weights: free vertices target a*_i = rho_i / H, supports keep w = 0;
//      method newton (no dual-length control), ipopt (l* >= 0 constraints) or flips (edge flips);
//   2. heights: Delta^w z = rho at free vertices, z = support height at supports (Eq. 25);
//   3. optional rise: the stress scale s (force densities q = s * star) is chosen so that the
//      maximum height above the lowest support equals the rise exactly (z = z_supports + z_loads / s);
//   4. optional self weight: loads += density * thickness * (1/3 of the 3D area of every lifted
//      triangle at the vertex), re-solved until the heights settle.
//
// H "auto" (problem.H empty) = sum_free rho / sum_free a*(w = 0) (DESIGN.md). A given H must satisfy
// sum_free rho / H < plan area: otherwise ff::Error is thrown with the admissible range.
//
// Free edges (issue 14): boundary vertices that are not supports form free chains (free_chains.h).
// Each chain's dual cells are closed at one dual point p_c, so its vertices are in horizontal and
// vertical equilibrium with no reaction: the weights stay in the chains' closure space, the stars
// of the chain edges get the closure's dual length (closure_lengths), and C is minimised there
// (weight_step.h; every method: ipopt keeps every closed dual length >= 0, flips never flip a chain
// edge). A chain that is straight or crosses itself cannot be closed: ff::ChainError (an ff::Error)
// names it and the fix; so is one that bulges outward for ipopt and flips, while newton closes it
// with its edges in tension (counted in tension_edges, the free edge's sag < 0).
//
// Results: exact equilibrium at free vertices, sum_j q_ij (z_i - z_j) = rho_i. Reactions are the
// forces the supports exert on the shell, R_b = rho_b e_z - sum_j q_bj (X_b - X_j) (3D), so
// sum_b R_b,z = total load (R_z > 0 upwards; the thrust on the support is -R_b).
// Units: plan lengths, loads in force, H in 1/length, q in force/length, axial force in force.
// The steps, each its own function: the weight step (weight_step.h: solveWeights), the heights
// with the stress scale for a rise (rise.h), the self-weight loop (self_weight.h) and the verdict
// (solve_verdict.h).
// Failures:
// - bad input (NaN / negative loads, non-planar plan, no free vertex, a free chain that cannot be
//   closed, infeasible H, unreachable rise, bad options) throws ff::Error: nothing to write;
// - a weight solver that fails (Newton on C: iteration cap, line-search stall, Eq. 8 lost; Ipopt:
//   any status but success, or a negative dual length after it; flips: Newton failing in a round)
//   does NOT throw: the best iterate (Newton: smallest capacity error; Ipopt: its last iterate) is
//   lifted exactly (Eq. 25 for those weights, so the equilibrium residual stays at round-off) and
//   the whole result comes back with converged = false, `failure` set and `message` = one line
//   naming the solver, status, iterations, capacity error and H, with a fix (weight_failure.h);
// - a shell that is produced but is not compression-only (ipopt/flips) or whose self weight did
//   not settle also comes back with converged = false and a message.
// Only if such a best iterate is not finite or cannot be lifted (singular) is ff::Error thrown.
// Cancellation (progress returned false) throws ff::Error("solve cancelled by the user").
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/shell_problem.h"
#include "formfinding/shell/solve_failure.h"
#include "formfinding/shell/solve_progress.h"
#include "formfinding/weights/capacity_weights.h"
#include "formfinding/weights/free_chains.h"
#include "solver/ipopt_problem.h"

namespace ff {

struct SolveWorkspace;

struct SelfSupportingOptions {
  CapacityOptions capacity;                // Newton on C (tolerance, iterations, Eq. 8 line search)
  IpoptOptions ipopt;                      // method ipopt
  int max_flip_rounds = 100;               // method flips
  double equilibrium_tolerance = 1e-9;     // converged needs equilibrium_residual <= this
  double self_weight_tolerance = 1e-10;    // heights settled: max |dz| <= tol * max |z - z_min|
  int max_self_weight_iterations = 100;
  // The weight solvers' start (#V; empty: w = 0). A warm start, e.g. the weights of the last solve
  // of the same plan (shell_session.h): entries at supports are ignored (w = 0 there), and with free
  // chains the start is projected onto the weights that close them (least squares). Not finite:
  // ff::Error.
  Eigen::VectorXd start_weights;
  // Factors kept from earlier solves of the same plan (solve_workspace.h), used as preconditioners
  // and updated; nullptr: every factor is the solve's own (the default, and what formfind solve does).
  SolveWorkspace* workspace = nullptr;
  void validate() const;                   // throws ff::Error naming the bad option
};

// One free chain of a solved shell (free_chains.h), for the report.
struct FreeEdgeFigures {
  std::vector<int> vertices;       // the chain in boundary order (end supports included when open)
  bool closed = false;             // an opening without support
  Eigen::Vector2d dual_point = Eigen::Vector2d::Zero();  // p_c in the force diagram (plan coordinates)
  double min_axial_force = 0, max_axial_force = 0;        // over the chain's edges (> 0: compression)
  // Between two distinct supports: the chain's largest distance in plan from the chord between
  // them, over the chord length (as "free_edges": {"sag": s}), > 0 inward (towards the plan),
  // < 0 for a chain that bulges outward. Empty for a closed chain or a loop with one support.
  std::optional<double> sag;
};

struct SelfSupportingResult {
  CompressionMethod method = CompressionMethod::Newton;
  TriMesh shell;                   // 3D shell: plan positions with z = heights, faces after flips
  Eigen::MatrixX2i edges;          // #E x 2 (i < j), the edges of `shell` in OpenMesh order
  Eigen::MatrixX3i faces;          // #F x 3 of `shell`
  std::vector<bool> support;       // #V
  Eigen::VectorXd weights;         // #V (0 at supports)
  Eigen::VectorXd heights;         // #V, z
  Eigen::VectorXd loads;           // #V, rho (with self weight when enabled)
  Eigen::VectorXd targets;         // #V, rho / H at free vertices, 0 at supports
  Eigen::VectorXd dual_areas;      // #V, a*(w)
  Eigen::VectorXd dual_lengths;    // #E, l* (with the free chains' closure on their edges)
  Eigen::VectorXd closure_lengths; // #E, or empty without free chains: what the closure adds to l*
  std::vector<FreeEdgeFigures> free_edges;  // one per free chain (empty: every boundary vertex supported)
  Eigen::VectorXd stars;           // #E, l* / l
  Eigen::VectorXd force_densities; // #E, q = stress_scale * star
  Eigen::VectorXd axial_forces;    // #E, q * 3D length (> 0: compression)
  Eigen::MatrixX3d reactions;      // #V x 3, zero at free vertices
  double H = 0;
  double stress_scale = 1;
  bool converged = false;          // equilibrium (+ compression-only for ipopt/flips, + self weight settled)
  std::string message;             // why not converged (one line, with a fix), or a summary
  SolveFailure failure = SolveFailure::None;  // why not converged (solve_failure.h)
  int iterations = 0;              // Newton steps (summed; flips: over all rounds) or Ipopt iterations
  int flips = 0;
  int flip_rounds = 0;
  int self_weight_iterations = 0;  // 0 without self weight
  std::optional<IpoptStatus> ipopt_status;  // method ipopt only
  int newton_iterations = 0;       // ipopt: the plain Newton steps that gave its start point
  int ipopt_rounds = 0;            // ipopt: working-set rounds (Ipopt solves)
  int ipopt_working_set = 0;       // ipopt: edges whose l* >= 0 constraints Ipopt saw
  int ipopt_active_constraints = 0; // ipopt: of those, at their bound (l* ~ 0): the targets are then met
                                   // only approximately (capacity_residual), a constrained optimum
  int tension_edges = 0;           // tension edges (tension_rule.h)
  std::vector<std::array<int, 2>> negative_edges;  // their vertex pairs
  double equilibrium_residual = 0; // max_free |sum_j q_ij (X_i - X_j) - rho_i e_z| / max rho (3D)
  double horizontal_residual = 0;  // its horizontal part alone (round-off unless a cell is open)
  double min_dual_length = 0;      // over edges with a free endpoint
  double capacity_residual = 0;    // max |a* - target| / target over free interior vertices (free
                                   // chain vertices share their weights and are not judged by it)
  double total_load = 0;           // sum of rho over all vertices
  double total_reaction = 0;       // sum of reaction z
  double max_height = 0;           // max z - min support z
  double seconds_weights = 0, seconds_heights = 0, seconds_total = 0;
};

// The automatic H of DESIGN.md for loads on `plan` with `support` flags: free load / the free
// vertices' circumcentric dual area, that area capped at 99% of the plan area (obtuse boundary
// triangles can push it past the plan area, which no H allows). Throws if no free load.
double automaticH(const TriMesh& plan, const Eigen::VectorXd& loads, const std::vector<bool>& support);

// Fills the figures of a shell that follow from R.weights, R.heights, R.loads, R.support, R.targets
// and R.stress_scale on the plan `wt` (#V vertices): edges, faces, dual lengths (plus
// R.closure_lengths when not empty) and areas, stars, force densities, axial forces, reactions,
// tension edges (tension_rule.h), min dual length, total load and reaction, equilibrium residual
// (3D, and its horizontal part), capacity residual (over free interior vertices with a non-zero
// target) and max height (above the lowest support); with `closure`, the free edges' figures.
// Used by the solve and by re-equilibration. Throws ff::Error when a vector has the wrong size.
void computeShellFigures(const WeightedTriangulation& wt, SelfSupportingResult& R,
                         const ChainClosure* closure = nullptr);

SelfSupportingResult solveSelfSupporting(const ShellProblem& problem, const SelfSupportingOptions& options = {},
                                         const SolveCallback& progress = {});

}  // namespace ff
