#pragma once
// Sphere packing of a solved self-supporting shell, and the alternation of packing with
// re-equilibrium (issue 4, `--reequilibrate`), callable from the CLI, the GUI and Python.
//
// packSolvedShell: packs result.shell on itself as reference (sphere_packing.h). Supports stay
// supports: boundary supports slide along the shell's boundary (BoundaryMode::Slide), interior
// supports (pillars) are fixed_vertices (appended to options.fixed_vertices), and so are boundary
// corners (solvedShellPins), which would otherwise slide around the corner onto the next side.
//
// packAndReequilibrate, method equilibrium-weights (default; shell_equilibrium_weights.h):
//   1. pack the current shell S_k (packSolvedShell);
//   2. loads recomputed on the packed plan (`loads_on_plan`, + self weight of the packed 3D shell);
//   3. keep the packed 3D shell and solve the weights that put IT in equilibrium: the square sparse
//      system sum_j (l*_ij(w)/l_ij)(z_i - z_j) = rho_i / s in the free weights (one LU; the stress
//      scale s is changed only if that removes every tension edge); S_{k+1} = the packed shell.
//   4. when those weights need tension, the closest compression-only weights (QP, Ipopt:
//      min |residual|^2 s.t. l* >= 0) are solved too, as a figure: the equilibrium residual they
//      leave (round.compression_residual) says how far compression-only equilibrium is.
//   The final shell is the packed shell itself (tangency = the packing's), in exact equilibrium,
//   possibly with tension edges. Another round re-packs the same shell, so rounds continue only
//   while the packing stopped at its iteration limit and then improves (by 2x); a packing with
//   folds or slivers ends the loop and keeps the previous shell.
// packAndReequilibrate, method capacity (the earlier alternation): round k packs S_k, takes the
// packed x, y as the new plan (same faces) and re-solves capacity weights + heights with the
// problem's method (solveSelfSupporting); stops when the re-solved tangency <= tolerance.
// Verdict (both methods): converged = final equilibrium AND tangency_max <= options.packing.tolerance
// AND no folded plan face AND (require_compression) no tension edge unless the initial shell had
// some; otherwise converged = false and `message` says which could not be met, with the figures.
//
// Measured (2 shared cores, Release; `formfind pack --project P --reequilibrate`):
//   407-vertex disk dome (tests), method newton:
//     equilibrium-weights: 1 round, 0.3 s: tangency 3.3e-12, residual 5.7e-15, 176 tension edges
//       (min l* -0.60); compression-only weights leave a residual of 0.134.
//     capacity: 9 rounds, 0.3 s: tangency 3.1e-9, residual 3.8e-15, 199 tension edges (min l* -0.25).
//   projects/dome (4196 vertices, method flips for the initial solve), equilibrium-weights: 1 round,
//     5.7 s (packing 0.55 s, LU + QP 5.1 s): tangency 2.2e-9, residual 1.4e-13, 2461 tension edges
//     of 12393 (min l* -111, i.e. near-singular weights), compression-only residual 0.107 -> exit 2.
//     method newton: equilibrium-weights 1 round, 3.1 s, tangency 6.9e-10, residual 5.0e-14, 2465
//     tension edges (min l* -4.0), compression-only residual 0.112; capacity 6 rounds, 3.3 s,
//     tangency 2.6e-9, residual 4.0e-14, 2418 tension edges (min l* -0.12: the same count with
//     30-900x milder dual lengths than equilibrium-weights). Capacity with flips diverges (tangency 1.0, 1.5, then a folding packing); with
//     ipopt (l* >= 0 in every re-solve) Ipopt hit its iteration limit in every round and the
//     tangency went 10.5, 15.7, 10.6, 4.9, 8.8, 24, 17, 25 in 8 rounds (1340 s).
//   projects/pillars (2777 vertices, ipopt) and projects/courtyard (2809, flips): the packing of the
//     solved shell does not converge (tangency 0.65 / 0.93, pins at the pillars and corners; see
//     packSolvedShell), so neither method can meet the tolerance. equilibrium-weights: residual
//     9.8e-13 / 4.4e-11, 3089 / 3813 tension edges (min l* -321 / -2772), compression-only residual
//     1.04 / 0.28, 1 round, 11.9 s / 10.2 s (a second packing of the stalled packing took 58 s on
//     the courtyard and ended worse, 1.13: a stalled packing is no longer repeated).
//     Table: bench/README.md, "Packing + re-equilibration".
// Why compression fails on a packed shell (measured on projects/dome): the packed plan has 2363
// non-Delaunay edges of 12201 interior ones (the solved plan: 37) and the packed shell 2339
// convex ("non-dome") creases (the solved shell: 129). Vertical equilibrium with l* >= 0 needs the
// plan to be regular for near-circumcentric weights and the surface to crease downwards; the
// incircle packing moves the vertices (along the shell) into a triangulation that is neither. The
// weights are then unique (square system) and need tension; keeping compression needs a different
// shape (residual 0.107 at this one). Tried and dropped: re-lifting the heights with the
// compression-only QP weights (the stars of the active edges are ~0: max height 4022 m on the
// 5 m dome), and a joint (weights, heights) nearest-compression-shell Ipopt problem (hit 1000
// iterations in 16-150 s per round on 407 vertices and flattened the shell).
// A solve that throws inside the loop ends it: the last good shell is kept, converged = false,
// the message names the round. Bad options throw ff::Error before any work.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "formfinding/project.h"
#include "formfinding/self_supporting.h"
#include "formfinding/shell_equilibrium_weights.h"
#include "formfinding/sphere_packing.h"

namespace ff {

// The vertices a solved shell's packing keeps fixed: interior supports, and boundary vertices where
// the boundary turns by more than corner_angle_deg (3D angle between consecutive boundary edges).
std::vector<int> solvedShellPins(const SelfSupportingResult& result, double corner_angle_deg = 30);
PackingResult packSolvedShell(const SelfSupportingResult& result, PackingOptions options,
                              const PackingProgress& progress = {});

// Vertex loads (force, >= 0, #V) on a plan with the original vertex order.
using LoadsOnPlan = std::function<Eigen::VectorXd(const TriMesh& plan)>;

// How the packed shell is brought back into equilibrium (see the top of this header).
enum class ReequilibrateMethod {
  EquilibriumWeights,  // default: keep the packed shell, solve the weights that balance it
  Capacity             // re-solve capacity weights + heights on the packed plan (the old alternation)
};
const char* toString(ReequilibrateMethod m);
// "equilibrium-weights" | "capacity"; throws ff::Error naming the value otherwise.
ReequilibrateMethod parseReequilibrateMethod(const std::string& name);

struct ReequilibrateOptions {
  ReequilibrateMethod method = ReequilibrateMethod::EquilibriumWeights;
  PackingOptions packing;        // tolerance = the tangency the final shell must meet
  SelfSupportingOptions solve;
  ShellEquilibriumOptions equilibrium;  // method equilibrium-weights
  int rounds = 12;               // packing / re-solve alternations, > 0 (stops early when met)
  // A compression-only initial shell must stay compression-only: converged = false when the final
  // shell has tension edges (l* < 0) and the initial one had none.
  bool require_compression = true;
  void validate() const;         // throws ff::Error naming the bad option
};

// Figures of one round: the packing (of the shell before the re-solve) and the re-solved shell.
struct ReequilibrateRound {
  int round = 0;
  // packing of S_k
  double pack_tangency_max = 0, pack_tangency_rms = 0, pack_hausdorff = 0, pack_min_angle_deg = 0;
  int pack_folded_faces = 0, pack_iterations = 0;
  bool pack_converged = false;
  double pack_seconds = 0;
  // re-solved shell S_{k+1}
  double tangency_max = 0, tangency_rms = 0;  // of S_{k+1}
  double min_angle_deg = 0;                   // of S_{k+1} (3D)
  int folded_faces = 0;                       // plan faces of S_{k+1} not counter-clockwise
  double equilibrium_residual = 0, min_dual_length = 0, capacity_residual = 0, max_height = 0;
  int tension_edges = 0;
  bool solved = false;                        // false: the round ended before / in the re-solve
  bool solve_converged = false;
  double solve_seconds = 0;                   // capacity: the re-solve; equilibrium-weights: weights + lift
  double stress_scale = 1;                    // of S_{k+1}
  // method equilibrium-weights: the weights that balance the packed shell (shell_equilibrium_weights.h)
  std::string weights_solver;                 // "lu" or "lu+scale" (empty: capacity)
  double weights_residual = 0;                // equilibrium residual of the packed shell in them
  int weights_exact_tension_edges = 0;        // their tension edges
  double weights_exact_min_dual_length = 0;
  // when they need tension: the best compression-only weights (QP), residual left (-1: not run)
  double compression_residual = -1;
  std::string compression_status;             // Ipopt status of that QP
};

struct ReequilibrateResult {
  SelfSupportingResult shell;    // the final, re-solved shell (or the initial solve if round 1 failed)
  PackingResult packing;         // the last packing
  std::vector<ReequilibrateRound> rounds;
  double initial_tangency_max = 0;  // of the initial solved shell
  int initial_tension_edges = 0;
  double tangency_max = 0, tangency_rms = 0, min_angle_deg = 0;  // of the final shell
  int folded_faces = 0;
  Eigen::VectorXd radii;         // #V sphere radii of the final shell (mean corner tangent length)
  bool converged = false;
  std::string message;
  double seconds = 0;
};

// `initial`: the solved shell of `problem` (solveSelfSupporting(problem, options.solve)).
ReequilibrateResult packAndReequilibrate(const ShellProblem& problem, const SelfSupportingResult& initial,
                                         const LoadsOnPlan& loads_on_plan, const ReequilibrateOptions& options);
// Builds the problem from the project, solves it, and runs the loop with the project's load spec.
ReequilibrateResult packAndReequilibrate(const Project& project, const ReequilibrateOptions& options);

// report.json content: the final shell's solveReport at the top level (converged / message = the
// combined result; solve_converged / solve_message = the solve alone), "rounds" (packing and solve
// figures per round), "final" (both at the end; hausdorff = the last packing against the shell it
// packed), "packing" (packingReport of the last packing).
nlohmann::json reequilibrateReport(const ReequilibrateResult& result, const ReequilibrateOptions& options);
// packing report (packing_report.json / report.json of formfind pack) of one packing result.
nlohmann::json packingReport(const PackingResult& result, const PackingOptions& options);
// `formfind solve` with a "packing" section: packs the solved shell (packSolvedShell) and writes
// DIR/packed.obj, DIR/spheres.csv and DIR/packing_report.json (packingReport) next to the solve
// results. Returns the packing (converged = false when it did not pack; files written anyway).
PackingResult packSolvedShellIntoFolder(const std::string& dir, const SelfSupportingResult& result,
                                        const PackingOptions& options, const PackingProgress& progress = {});
// Writes DIR/packed.obj (mesh) and DIR/spheres.csv (id,x,y,z,radius) atomically.
void writePackingFiles(const std::string& dir, const TriMesh& mesh, const Eigen::VectorXd& radii);

}  // namespace ff
