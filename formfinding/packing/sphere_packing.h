#pragma once
// Incircle / sphere packing of a triangle mesh on a reference surface (de Goes et al. 2014, §6.3),
// and the baseline of Schiftner et al. 2009. Works on open or closed meshes of any genus; vertex
// order and faces are kept (only positions move).
//
// Method DeGoes: minimise E(x) = min_w S_i(x, w) (Eq. 29, see incircle_energy.h) over positions.
//   The inner minimum over w is one Poisson solve (Eq. 28 with incentres). By default it is
//   re-solved at every evaluation, and the x-gradient of E is dS_i/dx at w* (envelope theorem);
//   WeightUpdate::Alternate is the paper's alternation (w fixed during each position round).
//   Triangle weighting (TriangleWeighting): Fixed (initial areas, default), Uniform, or
//   CurrentArea (Eq. 29 as printed). How often each packs from bad starts: bench/README.md,
//   "Robustness".
// Method Schiftner: minimise sum over interior edges ij (faces ijk, jim) of
//   (l_im + l_jk - l_mj - l_ki)^2, the tangential-quad condition of touching incircles.
//
// Position step (InnerSolver): Levenberg-Marquardt on the residual form over tangential coordinates
// and weights jointly (default), or L-BFGS (LBFGSpp) on E(u) as the paper does (their evaluation
// counts and times: bench/README.md, "Time against size").
//
// Shape retention (both methods): vertices move in the tangent plane of their closest reference
// face (interior), along the tangent of their closest reference boundary segment (boundary), or
// not at all (fixed), and are projected back onto the reference surface / boundary curves (CGAL
// AABB trees). A boundary vertex that moves on the surface (BoundaryMode::Free, the vertices of
// free_edges) may leave the reference outward: the reference is extended beyond the
// boundary segments within 1.5 mean edge lengths of such vertices by a skirt 2 mean edge lengths
// wide in the planes of their faces (surface_projector.h), and `hausdorff` measures the distance to
// the reference itself. L-BFGS: each outer iteration linearises at the current vertices, minimises over
// those tangential coordinates, then projects. Gauss-Newton: every trial step is projected and
// its residual evaluated on the reference, and an accepted step re-linearises where the vertices
// landed, so a round converges to a packing on the reference itself. Its J^T J is assembled into a
// fixed pattern, analysed by CHOLMOD once per run, factorised per step (the last factor
// preconditions CG instead after a step that cut the residual 1e4-fold: solver/levenberg_marquardt.h).
// Evaluations that fold a triangle (normal turned by more than 90 degrees within the round, L-BFGS,
// or within the step, Gauss-Newton, which also keeps faces oriented like the reference at their
// corners) or make one degenerate return +inf / are rejected.
// Outer iterations stop when tangency_max <= tolerance (tangency.h), on stall, or at the limit.
//
// Success (converged = true) requires tangency_max <= tolerance (and free_edge_shape <= tolerance
// with free edges), no folded face (orientation flipped against the reference) and no sliver
// (minimum angle >= sliver_angle_deg). Otherwise
// converged = false and `message` says why in one line (pinned vertices, folds, stall).
// Bad input throws ff::Error (one line): non-finite coordinates, unused vertices, a reference that
// does not cover the mesh (a vertex farther than max_reference_distance * reference diagonal),
// boundary sliding on a reference without boundary, fixed-vertex ids out of range.
//
// The pieces: surface_retraction.h (vertex freedoms, tangent frames, projection onto the
// reference), packing_residuals.h (both energies in residual form with their Jacobians),
// normal_equations_assembly.h and packing_least_squares.h (a Gauss-Newton round), face_orientation.h
// (fold tests), packing_verdict.h (status and message); the numerics are solver/levenberg_marquardt.h,
// solver/conjugate_gradient.h and solver/lbfgs_minimizer.h.
#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/packing/free_edge_shape.h"
#include "formfinding/packing/incircle_energy.h"
#include "formfinding/packing/surface_retraction.h"

namespace ff {

enum class PackingMethod { DeGoes, Schiftner };
enum class WeightUpdate { EveryEvaluation, Alternate };
// Position step of each outer iteration: L-BFGS on E(u) (weights re-solved per evaluation), or
// Levenberg-Marquardt on the residual form over tangential coordinates and weights jointly (one
// sparse Cholesky per step; far fewer evaluations on large meshes).
enum class InnerSolver { Lbfgs, GaussNewton };
const char* toString(InnerSolver s);
const char* toString(PackingMethod m);
const char* toString(WeightUpdate u);

struct PackingOptions {
  PackingMethod method = PackingMethod::DeGoes;
  TriangleWeighting weighting = TriangleWeighting::Fixed;
  WeightUpdate weight_update = WeightUpdate::EveryEvaluation;
  TriangleCenter center = TriangleCenter::Incenter;  // Barycenter: well-centring (§6.2, DeGoes only)
  int max_outer_iterations = 30;    // linearise / minimise / project rounds
  InnerSolver inner_solver = InnerSolver::GaussNewton;
  int max_inner_iterations = 2000;  // L-BFGS / Gauss-Newton iterations per round
  int lbfgs_memory = 6;
  double tolerance = 1e-8;          // target tangency_max (Incenter); relative energy change (Barycenter)
  std::vector<int> fixed_vertices;  // pins: never move (boundary supports that may slide along the
                                    // boundary curve: leave them out and use BoundaryMode::Slide)
  BoundaryMode boundary = BoundaryMode::Slide;  // boundary vertices slide on the reference boundary
  std::vector<FreeEdgeChain> free_edges;  // a shell's free edges: their vertices move on the surface
                                          // whatever `boundary` says (pins win), each edge only as a
                                          // whole (free_edge_shape.h); needs InnerSolver::GaussNewton
  double sliver_angle_deg = 1.0;    // a result with a smaller angle is a failure
  double max_seconds = 0;           // wall-clock limit (0: none); hitting it is reported, not thrown
  double max_reference_distance = 1e-2;  // input check, fraction of the reference's bbox diagonal
  void validate() const;            // throws ff::Error naming the bad option
};

struct PackingIterate {
  int outer = 0;           // outer iteration (1-based)
  int evaluations = 0;     // objective evaluations so far
  double energy = 0;       // normalised energy (see PackingResult::energy)
  double tangency_max = 0; // after the projection of the last completed round (-1 before the first)
  double seconds = 0;
  bool end_of_round = false;  // true for the call after an outer iteration's projection
};
// Called after every evaluation and every outer iteration; return false to cancel.
using PackingProgress = std::function<bool(const PackingIterate&)>;

// How a packing ended (packing_verdict.h); converged == (status == Packed).
enum class PackingStatus { Packed, Folded, TimeLimit, Cancelled, NotConverged };
const char* toString(PackingStatus s);

struct PackingResult {
  TriMesh mesh;                 // the packed mesh (input connectivity, new positions)
  Eigen::VectorXd weights;      // #V, w*(x) of the final mesh (length^2; DeGoes / well-centring)
  Eigen::VectorXd radii;        // #V sphere radii = mean corner tangent length (tangency.h)
  int iterations = 0;           // outer iterations
  int evaluations = 0;          // energy evaluations (each = one weight solve in DeGoes)
  int factorizations = 0;       // Gauss-Newton: numeric Cholesky factorisations of J^T J (+ damping)
  double energy = 0;            // S/(h^2 mean beta) (DeGoes) or sum r^2 / h^2 (Schiftner); h = mean edge length
  double tangency_max = 0, tangency_rms = 0;
  double hausdorff = 0;         // max vertex distance to the reference / reference bbox diagonal
  int pinned = 0;               // vertices that did not move (pins, and the boundary under BoundaryMode::Fixed)
  int free_edges = 0;           // chains in PackingOptions::free_edges
  double free_edge_shape = 0;   // largest free-edge shape row |r| (free_edge_shape.h; 0 without free edges)
  double free_edge_offset = 0;  // how far the free edges moved in plan, the largest |o_v| (a length)
  double min_angle_deg = 0;
  int folded_faces = 0;         // faces whose orientation flipped against the reference
  double seconds = 0;
  bool converged = false;
  bool cancelled = false;
  PackingStatus status = PackingStatus::NotConverged;
  std::string message;
  std::vector<PackingIterate> history;  // one entry per outer iteration
};

PackingResult packMesh(const TriMesh& mesh, const TriMesh& reference, const PackingOptions& options = {},
                       const PackingProgress& progress = {});

// Smallest interior angle in degrees over all faces (mesh_geometry.h's minimumAngleDegrees).
double minimumAngleDeg(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F);

}  // namespace ff
