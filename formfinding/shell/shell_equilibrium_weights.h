#pragma once
// The weights that put a GIVEN 3D shell in equilibrium (issue 4, re-equilibration after packing;
// de Goes et al. 2014, §6.1, Eq. 25 read the other way round).
//
// The capacity targets a*_i = rho_i / H are one choice of weights; any weights w whose dual
// lengths are >= 0 give a compression-only shell through Delta^w z = rho. Here the shell (x, y, z)
// is kept and the weights are the unknowns. At every free vertex i (plan = the shell's x, y):
//
//   r_i(w, t) = sum_j (l*_ij(w) / l_ij) (z_i - z_j) - t rho_i = 0,     t = 1 / s  (stress scale s)
//
// l*(w) = l*(0) + J w is affine in w (WeightedTriangulation::dualLengthJacobian), so with the
// supports' weights kept at 0 this is a square sparse linear system in the free weights:
//   A w_F = t rho_F - G_F l*(0),   A = G_F J_F   (n_F x n_F, the 1-ring pattern),
// G = the #V x #E matrix with G(i,e) = (z_i - z_j) / l_e for e = (i,j). A is the weighted
// Laplacian of the shell's own height creases (symmetric, checked in the tests; definite when
// every crease bends downwards, indefinite otherwise), solved by one sparse LU. Horizontal equilibrium holds
// for any w (closed orthogonal plan dual).
//
// Unknowns beyond the square system (ShellEquilibriumOptions):
//   - free_stress_scale: t is a 1-D unknown: w = w0 + t w1 (two solves with one factorisation),
//     l*(t) = a + t c is affine, and t > 0 maximising min l* over edges with a free endpoint is
//     found exactly (concave piecewise-linear maximum); it is taken only when it removes every
//     tension edge (else the given s is kept). s = 1/t scales every force density.
//   - when the exact solution still has tension (min l* < -tolerance) and enforce_compression:
//     min 1/2 |(A w - t rho + G l*(0)) / max rho|^2  s.t.  l*_e(w) >= 0 on edges with a free
//     endpoint, (t > 0 when free), by Ipopt (solver/ipopt_problem.h). The result is compression-
//     only but not in equilibrium (residual > 0): its residual measures how far the shell is from
//     compression-only equilibrium. These weights are a figure, not a shell to lift (their active
//     edges' stars are ~0).
//
// Sizes: shell #V vertices (3D; the plan is its x, y), support #V flags, loads #V (force, >= 0).
// Units: weights length^2, dual lengths length, loads force, s in force/length (q = s * l*/l).
// Signs: rho > 0 downwards, z up, l* >= 0 compression (DESIGN.md).
// Residual figure: max_free |s * sum_j star_ij (z_i - z_j) - rho_i| / max_free rho (the same
// measure as SelfSupportingResult::equilibrium_residual).
// Failure behaviour: bad sizes, no support, no free vertex, a degenerate plan triangle or a
// singular A throw ff::Error (one line). An Ipopt failure is reported (converged = false,
// message), never thrown.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <optional>
#include <string>
#include <vector>

#include "formfinding/mesh/mesh.h"
#include "formfinding/shell/self_supporting.h"
#include "solver/ipopt_problem.h"

namespace ff {

struct ChainClosure;

struct ShellEquilibriumOptions {
  bool free_stress_scale = true;     // t = 1/s is an unknown (maximises min l*); false: t = 1/stress_scale
  bool enforce_compression = true;   // QP with l* >= 0 when the exact weights give tension
  double equilibrium_tolerance = 1e-10;
  IpoptOptions ipopt;                // the QP
  void validate() const;             // throws ff::Error naming the bad option
};

struct ShellEquilibriumWeights {
  Eigen::VectorXd weights;          // #V, 0 at supports
  double stress_scale = 1;          // s (q = s * star)
  Eigen::VectorXd dual_lengths;     // #E plan dual lengths l*(w)
  double equilibrium_residual = 0;  // see the header
  double min_dual_length = 0;       // over edges with a free endpoint
  int tension_edges = 0;            // tension edges (tension_rule.h)
  bool exact = false;               // equilibrium_residual <= equilibrium_tolerance
  bool compression_only = false;    // tension_edges == 0
  bool converged = false;           // exact && compression_only
  std::string solver;               // "lu", "lu+scale" or "ipopt"
  std::optional<IpoptStatus> ipopt_status;  // only when the QP ran
  int ipopt_iterations = 0;
  double exact_min_dual_length = 0; // min l* of the exact (LU) solution, before any QP
  int exact_tension_edges = 0;
  double seconds = 0;
  std::string message;
};

// The linear system of one shell (the plan geometry and the heights are fixed at construction).
class ShellEquilibriumSystem {
 public:
  // shell: 3D triangle mesh (plan = its x, y); support: #V flags.
  ShellEquilibriumSystem(const TriMesh& shell, const std::vector<bool>& support);
  int numVertices() const { return nv_; }
  int numFree() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& freeVertices() const { return free_; }
  const Eigen::MatrixX2i& edges() const { return edges_; }
  const Eigen::VectorXd& planEdgeLengths() const { return lengths_; }
  const Eigen::VectorXd& heights() const { return z_; }
  const Eigen::SparseMatrix<double>& matrix() const { return A_; }          // n_F x n_F
  const Eigen::VectorXd& zeroWeightTerm() const { return g0_; }             // n_F: G_F l*(0)
  const Eigen::SparseMatrix<double>& dualLengthJacobianFree() const { return J_free_; }  // #E x n_F
  const Eigen::VectorXd& dualLengthsAtZero() const { return l0_; }          // #E
  // #V weights (0 at supports) from n_F free weights, and back.
  Eigen::VectorXd scatter(const Eigen::VectorXd& w_free) const;
  Eigen::VectorXd gather(const Eigen::VectorXd& w) const;
  // #E plan dual lengths for #V weights.
  Eigen::VectorXd dualLengths(const Eigen::VectorXd& w) const;
  // Relative residual max_free |s * (Delta^w z)_i - rho_i| / max_free rho for #V weights.
  double residual(const Eigen::VectorXd& w, const Eigen::VectorXd& loads, double stress_scale) const;
  // Edges with a free endpoint.
  const std::vector<int>& constrainedEdges() const { return constrained_; }

 private:
  int nv_ = 0;
  std::vector<bool> support_;
  std::vector<int> free_, free_index_, constrained_;
  Eigen::MatrixX2i edges_;
  Eigen::VectorXd lengths_, z_, l0_, g0_;
  Eigen::SparseMatrix<double> A_, J_free_, G_;
};

// Solves for the weights (and, when free, the stress scale) that put `shell` in equilibrium under
// `loads`. stress_scale: the fixed s when !free_stress_scale (else ignored).
ShellEquilibriumWeights solveShellEquilibriumWeights(const TriMesh& shell, const std::vector<bool>& support,
                                                     const Eigen::VectorXd& loads, double stress_scale,
                                                     const ShellEquilibriumOptions& options = {});

// The SelfSupportingResult of a 3D shell in the given weights (the figures of solveSelfSupporting:
// dual lengths, stars, q = s star, axial forces, reactions, tension edges, equilibrium residual,
// capacity residual against targets = rho / H at free vertices). converged = residual <=
// equilibrium_tolerance and, when require_compression, no tension edge (method is only recorded).
// closure: the plan's free chains (free_chains.h; weights in its space): their closure lengths join
// the dual lengths and the free edges' figures are filled; nullptr: every boundary vertex supported.
SelfSupportingResult shellResultFromWeights(const TriMesh& shell, const std::vector<bool>& support,
                                            const Eigen::VectorXd& weights, const Eigen::VectorXd& loads,
                                            double stress_scale, double H, CompressionMethod method,
                                            const SelfSupportingOptions& options, bool require_compression,
                                            const ChainClosure* closure = nullptr);

}  // namespace ff
