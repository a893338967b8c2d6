#pragma once
// Linear least squares under linear inequality rows, by a primal-dual interior point (Mehrotra's
// predictor-corrector, with at most 2 of Gondzio's centrality correctors while the step is < 0.9):
//
//   min_x 1/2 |M x - c|^2   s.t.   K x >= b
//
// M: p x n, K: m x n (both sparse; a few dense columns are fine, see below), c: p, b: m, x: n.
// A convex QP. With slacks r = K x - b >= 0 and duals y >= 0 its optimality (KKT) conditions are
//   M^T (M x - c) = K^T y   (stationarity),   K x - b = r >= 0,   y >= 0,   r_i y_i = 0.
// Each iteration solves one SPD system (M^T M + K^T diag(y/r) K + delta I) dx = ... twice
// (predictor and corrector) with one CHOLMOD numeric factorisation (solver/sparse_cholesky.h; the
// symbolic analysis is done once, the pattern never changes), the corrector's solve refined (at most
// 2 steps of iterative refinement against the matrix without delta: y / r spans many decades near
// the end).
// delta is a tiny regularisation of the Newton matrix only (the residuals are always those of the
// problem itself), raised when a factorisation fails. The start x0 need not be feasible (an
// infeasible-start interior point): r starts at max(K x0 - b, a positive floor), y at 1.
// Dense columns (e.g. one global unknown coupled to every row) cost one dense row of the factor:
// CHOLMOD's AMD ordering puts rows of high degree last, so they add no fill to the sparse part.
// M^T M + K^T K must be positive definite (K alone may supply what M lacks); else delta I does.
// A dense ROW of M or K makes the Newton matrix dense (its pairs are stored): not for those.
// Convergence (all three, relative to the data's size): primal |K x - b - r|_inf <= tolerance
// (1 + |b|_inf) and <= primal_tolerance absolutely, dual |M^T (M x - c) - K^T y|_inf <= tolerance
// (1 + max(|M^T c|_inf, |M^T (M x - c)|_inf)), the duality gap r^T y <= tolerance (1 + f),
// f = 1/2 |M x - c|^2 (so f is within ~tolerance (1 + f) of the optimum; x itself, at a degenerate
// optimum, e.g. an active row with a zero dual, only to ~sqrt(tolerance)).
// Failure is reported in `status` (never thrown): the last iterate is returned. Bad sizes or
// non-finite data throw std::invalid_argument.
// Units: those of the caller's rows; scale M, c and K rows to O(1) for the tolerances to mean
// the same thing everywhere.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

namespace ff {

struct InequalityLeastSquaresOptions {
  double tolerance = 1e-10;        // relative, see the header
  double primal_tolerance = 1e-12; // absolute bound on |K x - b - r|_inf at convergence
  int max_iterations = 200;
  double max_seconds = 1e6;        // wall
  double regularization = 1e-14;   // delta, relative to the largest diagonal of M^T M + K^T K
  void validate() const;           // throws std::invalid_argument naming the bad option
};

enum class InequalityLeastSquaresStatus {
  Converged,
  MaximumIterations,
  MaximumSeconds,
  Cancelled,            // the progress callback returned false
  FactorizationFailed,  // the Newton matrix stayed indefinite under the largest delta
  Stalled,              // steps of length ~0 (e.g. an infeasible K x >= b)
};
const char* toString(InequalityLeastSquaresStatus s);

struct InequalityLeastSquaresIterate {
  int iteration;                // 0 = the start
  double value;                 // 1/2 |M x - c|^2
  double primal_infeasibility;  // |K x - b - r|_inf
  double dual_infeasibility;    // |M^T (M x - c) - K^T y|_inf
  double complementarity;       // r^T y / m
};
using InequalityLeastSquaresProgress = std::function<bool(const InequalityLeastSquaresIterate&)>;  // false: stop

struct InequalityLeastSquaresResult {
  Eigen::VectorXd x;        // n
  Eigen::VectorXd y;        // m duals (>= 0)
  Eigen::VectorXd slack;    // m, r = K x - b at convergence (>= 0)
  double value = 0;         // 1/2 |M x - c|^2 at x
  InequalityLeastSquaresStatus status = InequalityLeastSquaresStatus::MaximumIterations;
  bool success = false;     // status == Converged
  int iterations = 0;
  int factorizations = 0;   // numeric factorisations (more than iterations when delta was raised)
  double primal_infeasibility = 0, dual_infeasibility = 0, complementarity = 0;  // at x (see the iterate)
};

// progress: called at the start and after every iteration (optional).
InequalityLeastSquaresResult solveInequalityLeastSquares(const Eigen::SparseMatrix<double>& M, const Eigen::VectorXd& c,
                                                         const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& b,
                                                         const Eigen::VectorXd& x0,
                                                         const InequalityLeastSquaresOptions& options = {},
                                                         const InequalityLeastSquaresProgress& progress = {});

}  // namespace ff
