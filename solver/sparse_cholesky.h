#pragma once
// Sparse symmetric positive definite solves with CHOLMOD (supernodal, through Eigen).
// The symbolic analysis (fill-reducing ordering, elimination tree) is done once by analyze() and
// reused by every factorize() of a matrix with the same pattern: Newton iterations and repeated
// height lifts pay only the numeric factorisation.
// Matrices are n x n, both triangles stored or lower only; only the lower triangle is read.
// The analysed pattern is kept (a copy of its column starts and row indices): factorize() of a
// matrix with another pattern analyses that one first, so a factor is never computed on a stale
// analysis, and samePattern() tells a caller (a warm re-solve) whether its matrix fits the factor.
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace ff {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  // Symbolic analysis of A's pattern; later factorize() calls must pass the same pattern.
  void analyze(const Eigen::SparseMatrix<double>& A);
  bool analyzed() const { return analyzed_; }
  bool factored() const { return factored_; }
  // A has the analysed pattern (same size, column starts and row indices; O(nnz)).
  bool samePattern(const Eigen::SparseMatrix<double>& A) const;
  int analyses() const { return analyses_; }              // symbolic analyses so far (benches, tests)
  int factorizations() const { return factorizations_; }  // numeric factorisations so far
  // Numeric factorisation A = L L^T (A + shift I when shift > 0). False when A is not positive
  // definite (CHOLMOD reports a non-positive pivot); the object then holds no valid factor.
  bool factorize(const Eigen::SparseMatrix<double>& A, double shift = 0.0);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> llt_;
  bool analyzed_ = false;
  bool factored_ = false;
  int analyses_ = 0, factorizations_ = 0;
  Eigen::Index rows_ = 0;
  std::vector<int> outer_, inner_;  // the analysed pattern
};

}  // namespace ff
