#pragma once
// Conjugate gradients for A x = b, A symmetric positive definite (n x n; only the lower triangle
// is read), preconditioned by the Cholesky factor of a nearby SPD matrix (e.g. the factor of an
// earlier matrix with the same pattern): one product with A and one pair of triangular solves
// per iteration, against one numeric factorisation for a direct solve. Or by any symmetric
// positive definite approximation M^-1 given as a function (e.g. one algebraic multigrid cycle).
//
// Starts from x = 0. Converged when |b - A x|_2 <= tolerance |b|_2 after an iteration (b = 0
// gives x = 0 at once). Not converged after max_iterations iterations, or when a search direction
// has p^T A p <= 0 (A not positive definite, or not finite: `indefinite` is then set); x then holds
// the last iterate.
// With give_up_when_slow, also not converged as soon as, from iteration kSlowCheck on, the mean
// residual reduction per iteration so far would not reach the tolerance by max_iterations: a caller
// that factorises A when CG fails then pays a few iterations for a poor preconditioner, not all.
// Failure is the returned flag, never thrown.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

#include "solver/sparse_cholesky.h"

namespace ff {

// The first iteration after which give_up_when_slow judges the rate.
constexpr int kSlowCheck = 6;

struct ConjugateGradientResult {
  bool converged = false;
  int iterations = 0;  // iterations done (products with A)
  bool indefinite = false;  // stopped at a direction with p^T A p <= 0 (or not finite)
};

// z = M^-1 r for a symmetric positive definite M (size of r).
using Preconditioner = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// x is resized to b.size(); `preconditioner` must hold a factor of an n x n matrix.
ConjugateGradientResult preconditionedConjugateGradient(const Eigen::SparseMatrix<double>& A,
                                                        const SparseCholesky& preconditioner, const Eigen::VectorXd& b,
                                                        double tolerance, int max_iterations, Eigen::VectorXd& x,
                                                        bool give_up_when_slow = false);
ConjugateGradientResult preconditionedConjugateGradient(const Eigen::SparseMatrix<double>& A,
                                                        const Preconditioner& preconditioner, const Eigen::VectorXd& b,
                                                        double tolerance, int max_iterations, Eigen::VectorXd& x,
                                                        bool give_up_when_slow = false);

}  // namespace ff
