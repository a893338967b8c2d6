#pragma once
// Sphere packing of a solved self-supporting shell, and the alternation of packing with
// re-equilibrium (issue 4, `--reequilibrate`), callable from the CLI, the GUI and Python.
//
// packSolvedShell: packs result.shell on itself as reference (sphere_packing.h). Supports stay
// supports: boundary supports slide along the shell's boundary (BoundaryMode::Slide), interior
// supports (pillars) are fixed_vertices (appended to options.fixed_vertices), and so are boundary
// corners (solvedShellPins), which would otherwise slide around the corner onto the next side.
//
// packAndReequilibrate: round k = 1..rounds:
//   1. pack the current shell S_k (packSolvedShell);
//   2. new plan = the packed shell's x, y with the plan's z, the packed faces (= S_k's faces);
//   3. loads recomputed on the new plan (`loads_on_plan`; the Project overload uses
//      computeVertexLoads with the project's load spec), same supports, support heights, H spec,
//      rise, method and self weight; solveSelfSupporting gives S_{k+1}.
//   4. the tangency of S_{k+1} (tangency.h, from the mesh alone) is measured; the loop stops as
//      soon as it is <= options.packing.tolerance.
// The final shell is always a re-solved (equilibrium) shell. converged = the final solve
// converged AND final tangency_max <= tolerance AND no folded plan face AND (require_compression)
// no tension edge unless the initial shell had some; otherwise converged =
// false and `message` says which of the two (packing, equilibrium) could not be met. The message
// also names the tension edges of the final shell (method newton has no dual-length control: the
// packed plan is in equilibrium but may need tension members).
// Measured (407-vertex disk dome, uniform load, method newton, degoes/fixed packing): the
// re-solved tangency contracts by about 7.5x per round (1.5 -> 4e-2 -> 2.6e-3 -> ... -> 3.5e-9 in
// 9 rounds, 0.5 s), but the packed plan then has ~200 tension edges of ~1200 (0 before packing),
// so with require_compression it is reported as not met. projects/dome with method newton (4196
// vertices): 1.8 -> 3.6e-2 -> 9.3e-4 -> 3.4e-5 -> 1.3e-6 -> 5.1e-8 -> 3.3e-9 in 6 rounds, 5.8 s,
// 2414 tension edges of ~12500.
// Method flips changes the connectivity at every re-solve, so the packing does not carry over: it
// diverged (tangency 1.0, 1.5, then a folding packing) on the same plan.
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
