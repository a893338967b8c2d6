#pragma once
// Compression-only capacity weights by Ipopt (de Goes et al. 2014, §6.1, as in de Goes et al. 2013):
//
//   min_w C(w)  over the free weights, supports held at w = 0 (more generally at `fixed_weights`),
//   s.t.  l*_e(w) >= 0           on every edge e with a free endpoint (l* is affine in w),
//         |w_i - w_j| <= l_ij^2  (Eq. 8) on those edges, only when options.dual_metric is set.
//
// The objective is space_capacity.h's on the free weights (exact gradient a* - target, exact
// Hessian 1/2 Delta^w_FF). On the feasible set every edge at a free vertex has l* >= 0, so
// Delta^w_FF is a Laplacian with non-negative edge weights (PSD) and C is convex there: a KKT
// point is the global constrained minimum. At infeasible iterates C may be non-convex; Ipopt's
// inertia correction handles that. When the
// targets are reachable with all l* >= 0 the minimiser meets them; otherwise constraints are
// active and the result's capacity error says by how much the targets are missed.
// Start from good weights (e.g. plain Newton's) for a small working set (see the options).
// Internally the weights are scaled by the squared mean edge length, so the problem is O(1).
// Failure (Ipopt status other than Solve_Succeeded / Solved_To_Acceptable_Level, a dual length
// negative beyond the tension rule's zero-member allowance afterwards (tension_rule.h), or a loaded
// free vertex left with an empty dual cell, which could carry its load only with infinite heights:
// q = 0 on all its edges, measured by its diamonds sum_e 1/4 l_e max(l*_e, 0) <= kEmptyCell x target,
// with the closed l* at a free chain's vertices, whose plan cells are open) is returned, not
// thrown. On failure the linear program of compression_feasibility.h (its time capped at the
// failed solve's, at least 10 s) tells whether any weights
// make every dual length positive on this connectivity; when none do (a non-regular
// triangulation, e.g. concentric rings zipped by angle, where Ipopt can only reach the degenerate
// w_i = |x_i|^2 - R^2 with every dual cell empty), the message says so and points to
// method flips or re-meshing. The result: success = false, `failure` says why (a value for
// programs), `message` says it in one line (with Ipopt's status), and `weights` is the last
// iterate (the best Ipopt had),
// so that the caller can write it marked not converged. Never a silently wrong shell: callers
// must check `success`. Bad arguments throw ff::Error.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "formfinding/weights/closed_dual_lengths.h"
#include "formfinding/weights/compression_feasibility.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/weights/weight_space.h"
#include "solver/ipopt_problem.h"

namespace ff {

// A free vertex whose diamonds (sum of 1/4 l_e max(l*_e, 0) over its edges: its dual cell's area at
// w = 0) are at most this fraction of its (positive) target is "empty".
constexpr double kEmptyCell = 1e-6;

struct CompressionIpoptOptions {
  bool dual_metric = false;        // add Eq. 8 as linear constraints
  double min_dual_length = 0;      // lower bound on l*_e / mean edge length (>= 0)
  // Working set: Ipopt sees only the constraints of edges that may become active (l*/l below
  // working_set_star at the start or at w = 0; with Eq. 8 also edges whose |w_i - w_j| exceeds
  // (1 - working_set_star) l^2). After each solve the left-out constraints are checked: if none
  // is violated, the solution minimises C over a superset of the feasible set while being
  // feasible, so it is the full problem's minimiser; otherwise every near edge is added and Ipopt
  // runs again. A round that fails (the relaxed problem can be unbounded below: C is a cubic) is
  // repeated with every constraint; so is one whose C runs away (falls below its start by 4
  // |C(start)|), stopped at that iteration. Off: every edge from the start.
  bool working_set = true;
  double working_set_star = 0.1;
  IpoptOptions ipopt;              // tolerances, iteration limit, print level
  void validate() const;
};

// Why a compression solve did not succeed (None: it did).
enum class CompressionIpoptFailure {
  None,
  Cancelled,    // the progress callback stopped Ipopt (status UserRequestedStop)
  NotRegular,   // no weights make every dual length positive on this connectivity (the LP says so)
  IpoptFailed,  // Ipopt ended with a failing status (e.g. its iteration or time limit)
  EmptyCells,   // Ipopt's optimum leaves loaded free vertices with an empty dual cell
  Tension       // Ipopt succeeded but a dual length is negative by the tension rule
};

struct CompressionIpoptResult {
  bool success = false;           // Ipopt succeeded, no tension edge, no empty cell
  CompressionIpoptFailure failure = CompressionIpoptFailure::None;
  std::string message;            // why not, one line (empty on success)
  Eigen::VectorXd weights;        // #V (fixed entries as given); the last iterate on failure
  Eigen::VectorXd coordinates;    // #U: the weights' coordinates u in the solve's weight space
  IpoptStatus status = IpoptStatus::Unknown;  // Ipopt's return code (of the last round)
  int iterations = 0;
  double seconds = 0;
  double min_dual_length = 0;     // over edges with a free endpoint (length units)
  double max_rel_area_error = 0;  // over free vertices, |a* - target| / target
  int active_constraints = 0;     // l* constraints within 1e-9 mean edge length of their bound
  int rounds = 0;                 // Ipopt solves (working-set rounds)
  int working_set = 0;            // edges whose constraints Ipopt saw in the last round
  int empty_cells = 0;            // loaded free vertices whose diamonds are <= kEmptyCell * target
  double feasibility = -1;        // on failure: CompressionFeasibility::t_max (-1: the LP did not
                                  // finish within max(10 s, the failed solve's time))
};

// The same problem over an affine weight space w = offset + B u (weight_space.h), the objective
// SpaceCapacity (space_capacity.h): the vertices the space holds (zero rows of B) play the fixed
// ones, the constrained dual lengths are the plan's plus `extra` on every edge with a vertex that
// has a row (closed dual lengths: l*(w(u)) + extra(u), affine in u), u0 the start coordinates
// (#U). The capacity error is over the vertices with a column of their own (a free chain's
// vertices share theirs and cannot all meet their targets); empty cells over every vertex with a
// row. On failure the feasibility LP (compressionFeasibilityInSpace) explains it, over the same
// space and closed dual lengths. solveCompressionIpopt below is this on
// WeightSpace::allBut(fixed, fixed_weights) without an extra term.
CompressionIpoptResult solveCompressionIpoptInSpace(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                                    const WeightSpace& space, const ExtraDualLengths& extra,
                                                    const Eigen::VectorXd& u0,
                                                    const CompressionIpoptOptions& options = {},
                                                    const IpoptProgress& progress = {});

// targets: #V (used at free vertices); fixed: #V flags (true = weight held); fixed_weights: #V
// (empty: zeros); initial: #V starting weights (empty: fixed_weights).
CompressionIpoptResult solveCompressionIpopt(const WeightedTriangulation& wt, const Eigen::VectorXd& targets,
                                             const std::vector<bool>& fixed, const Eigen::VectorXd& fixed_weights = {},
                                             const Eigen::VectorXd& initial = {},
                                             const CompressionIpoptOptions& options = {},
                                             const IpoptProgress& progress = {});

}  // namespace ff
