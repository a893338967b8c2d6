#pragma once
// Sphere packing of a solved self-supporting shell, and the alternation of packing with
// re-equilibrium (issue 4, `--reequilibrate`), callable from the CLI, the GUI and Python.
//
// packSolvedShell: packs result.shell on itself as reference (sphere_packing.h). Supports stay
// supports: boundary supports slide along the shell's boundary (BoundaryMode::Slide), interior
// supports (pillars) are fixed_vertices (appended to options.fixed_vertices), and so are boundary
// corners and the supports at the ends of free edges (solvedShellPins), which would otherwise slide
// around the corner onto the next side. The vertices of free edges move on the shell
// (packingFreeEdges, appended to options.free_edges).
//
// packAndReequilibrate, method capacity (default): round k packs S_k, takes the packed x, y as the
// new plan (same faces), recomputes the loads on it (`loads_on_plan`) and re-solves weights and
// heights with the problem's own method, H and rise (solveSelfSupporting): S_{k+1}. The packing
// moves vertices along the shell, the re-solve moves them only vertically, so the alternation
// contracts: it stops when S_{k+1} itself has tangency_max <= options.packing.tolerance. A re-solve
// that does not converge ends the loop and keeps S_k (its best iterate is no shell to pack again).
// packAndReequilibrate, method equilibrium-weights (shell_equilibrium_weights.h): one round packs S_1,
//   keeps the packed 3D shell and solves the square sparse system for the weights that put IT in
//   equilibrium, sum_j (l*_ij(w)/l_ij)(z_i - z_j) = rho_i / s (one LU; the stress scale s changes
//   only if that removes every tension edge). When those weights need tension, the closest
//   compression-only weights (QP, Ipopt: min |residual|^2 s.t. l* >= 0) are solved as a figure
//   (round.compression_residual). Another round re-packs the same shell, so rounds continue only
//   while the packing stopped at its iteration limit and then improves (by 2x). Capacity is the
//   default; equilibrium-weights answers in one round what THIS packed shell needs, tension edges
//   included (measurements of both: bench/README.md, "Packing + re-equilibration").
// Verdict (both methods): converged = final equilibrium AND tangency_max <= options.packing.tolerance
// AND no folded plan face AND (require_compression) no tension edge unless the initial shell had
// some; otherwise converged = false and `message` says which could not be met, with the figures.
//
// A solve that throws inside the loop ends it: the last good shell is kept, converged = false,
// the message names the round. Bad options throw ff::Error before any work.
#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_equilibrium_weights.h"
#include "formfinding/packing/sphere_packing.h"

namespace ff {

// The vertices a solved shell's packing keeps fixed: interior supports, and boundary supports where
// the boundary turns by more than corner_angle_deg (3D angle between consecutive boundary edges)
// or where a free edge begins.
std::vector<int> solvedShellPins(const SelfSupportingResult& result, double corner_angle_deg = 30);
// The shell's free edges and openings for the packing (PackingOptions::free_edges), found from the
// shell and its support flags (free_chains.h; only those two fields of `result` are read): their
// vertices move on the shell, which the packing extends beyond them, each edge as a whole
// (free_edge_shape.h).
std::vector<FreeEdgeChain> packingFreeEdges(const SelfSupportingResult& result);
PackingResult packSolvedShell(const SelfSupportingResult& result, PackingOptions options,
                              const PackingProgress& progress = {});

// Vertex loads (force, >= 0, #V) on a plan with the original vertex order.
using LoadsOnPlan = std::function<Eigen::VectorXd(const TriMesh& plan)>;

// How the packed shell is brought back into equilibrium (see the top of this header).
enum class ReequilibrateMethod {
  Capacity,            // default: re-solve weights + heights on the packed plan, alternating with packing
  EquilibriumWeights   // keep the packed shell, solve the weights that balance it (one round)
};
const char* toString(ReequilibrateMethod m);
// "equilibrium-weights" | "capacity"; throws ff::Error naming the value otherwise.
ReequilibrateMethod parseReequilibrateMethod(const std::string& name);

struct ReequilibrateOptions {
  ReequilibrateMethod method = ReequilibrateMethod::Capacity;
  PackingOptions packing;        // tolerance = the tangency the final shell must meet
  SelfSupportingOptions solve;
  ShellEquilibriumOptions equilibrium;  // method equilibrium-weights
  int rounds = 20;               // packing / re-solve alternations, > 0 (stops early when met)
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
  std::optional<IpoptStatus> compression_status;  // Ipopt status of that QP (when it ran)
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

// Called after every round (also one that ended the loop), from the calling thread.
using RoundProgress = std::function<void(const ReequilibrateRound&)>;

// `initial`: the solved shell of `problem` (solveSelfSupporting(problem, options.solve)).
// Free edges: method capacity re-solves them like the first solve (the packing slides their vertices
// along the shell's boundary, so each chain keeps its arc and its closure); method
// equilibrium-weights throws ff::Error for a shell with free edges (initial.free_edges not empty).
ReequilibrateResult packAndReequilibrate(const ShellProblem& problem, const SelfSupportingResult& initial,
                                         const LoadsOnPlan& loads_on_plan, const ReequilibrateOptions& options,
                                         const RoundProgress& progress = {});
}  // namespace ff
