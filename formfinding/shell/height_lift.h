#pragma once
// The height lift of a self-supporting shell (de Goes et al. 2014, §6.1, Eq. 25):
//
//   (Delta^w z)_i = sum_j star_ij (z_i - z_j) = rho_i   at every free vertex i,
//   z_b given                                            at every support b.
//
// Only the free-free block L_FF of Delta^w is factorised; the supports enter the right-hand side
// through their coupling sum_b star_ib z_b. Units: stars dimensionless, loads rho in force, so z is
// in force units per unit force density (a length once the stress scale s is applied: z / s).
//
// HeightLifter keeps the symbolic factorisation of L_FF (CHOLMOD supernodal) for one mesh
// connectivity and one support set, so repeated lifts with new stars (Newton iterations, a GUI
// slider, self-weight iterations) pay only the numeric factorisation. When L_FF is not positive
// definite (negative stars = tension members, method "newton") it falls back to a sparse LDL^T,
// then LU; a singular L_FF (e.g. a free component without any support) throws ff::Error.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace ff {

class SparseCholesky;

class HeightLifter {
 public:
  // edges: #E x 2 vertex ids; support: #V flags (at least one true). Throws ff::Error when no
  // vertex is a support or the sizes disagree.
  HeightLifter(const Eigen::MatrixX2i& edges, const std::vector<bool>& support);
  ~HeightLifter();
  HeightLifter(const HeightLifter&) = delete;
  HeightLifter& operator=(const HeightLifter&) = delete;

  int numFree() const { return static_cast<int>(free_vertices_.size()); }

  // Numeric factorisation of L_FF for per-edge stars (#E). Throws ff::Error when singular.
  // reuse (a warm re-solve with nearby stars, shell_session.h): when the last factorisation was a
  // Cholesky one, L_FF is only assembled and that factor kept as the preconditioner of conjugate
  // gradients; each solve with it runs CG to a relative residual of 1e-14 (at most 40 iterations)
  // and factorises L_FF itself when CG does not get there (not positive definite, or too far).
  // The refinement of solve() then works against the exact L_FF, as after a factorisation.
  // preconditioner (not null): a factor of a matrix of L_FF's pattern to use in the same way, e.g. the
  // last Newton factor of the weights (space_laplacian.h assembles the same pattern); ignored when
  // it has another pattern or no factor. It must outlive the solves until the next factorize() or
  // releasePreconditioner().
  void factorize(const Eigen::VectorXd& stars, bool reuse = false, const SparseCholesky* preconditioner = nullptr);
  // Stops using factorize()'s preconditioner; solves need a new factorize() after this when it was
  // in use.
  void releasePreconditioner();
  int factorizations() const { return factorizations_; }  // numeric factorisations so far
  int cgIterations() const { return cg_iterations_; }      // CG iterations with a kept factor so far
  // #V heights: z_i solves Eq. 25 at free vertices, z_b = support_height_b at supports
  // (support_height has size #V; entries at free vertices are ignored), with one step of
  // iterative refinement (same factor), then up to three more against the residual of Eq. 25 in
  // its difference form sum_j star_ij (z_i - z_j) - rho_i evaluated in compensated arithmetic
  // (compensated_sum.h), each kept only if it shrinks that residual's largest entry: the residual
  // ends near the round-off of the heights themselves even where members carry 100x the load (free
  // chains). Needs factorize().
  Eigen::VectorXd solve(const Eigen::VectorXd& loads, const Eigen::VectorXd& support_height) const;
  // The refinement steps of solve() on given heights z (#V; supports are kept): for heights
  // combined from several solves (the rise: z0 + t z1) against loads (#V). Needs factorize().
  void refine(const Eigen::VectorXd& loads, Eigen::VectorXd& z) const;
  // True when the last factorisation was a Cholesky one (L_FF positive definite).
  bool positiveDefinite() const { return positive_definite_; }

 private:
  struct Factor;
  Eigen::VectorXd solveFactored(const Eigen::VectorXd& b) const;  // L_FF^-1 b
  void factorNumeric() const;  // factorises L_ (Cholesky, else LDL^T, else LU); throws when singular
  // rho_i - sum_j star_ij (z_i - z_j) at the free vertices (#free), in compensated arithmetic.
  Eigen::VectorXd freeResidual(const Eigen::VectorXd& loads, const Eigen::VectorXd& z) const;

  int num_vertices_ = 0;
  std::vector<int> free_index_, free_vertices_;
  Eigen::MatrixX2i edges_;
  Eigen::VectorXd stars_;
  Eigen::SparseMatrix<double> L_;
  std::unique_ptr<Factor> factor_;
  // Mutable: a solve with a kept factor (reuse) that CG cannot finish factorises L_ itself.
  mutable bool factored_ = false;
  mutable bool positive_definite_ = false;
  mutable bool kept_factor_ = false;  // factor_ is an earlier L_FF's Cholesky factor (reuse)
  mutable const SparseCholesky* preconditioner_ = nullptr;  // factorize()'s, while in use
  mutable int factorizations_ = 0, cg_iterations_ = 0;
};

// One-shot lift: factorise and solve once.
Eigen::VectorXd liftHeights(const Eigen::MatrixX2i& edges, const Eigen::VectorXd& stars,
                            const Eigen::VectorXd& loads, const std::vector<bool>& support,
                            const Eigen::VectorXd& support_height);

}  // namespace ff
