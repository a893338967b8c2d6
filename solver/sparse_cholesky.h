#pragma once
// Sparse symmetric positive definite solves with CHOLMOD (supernodal, through Eigen).
// The symbolic analysis (fill-reducing ordering, elimination tree) is done once by analyze() and
// reused by every factorize() of a matrix with the same pattern: Newton iterations and repeated
// height lifts pay only the numeric factorisation.
// Matrices are n x n, both triangles stored or lower only; only the lower triangle is read.
#include <Eigen/CholmodSupport>
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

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
  // Numeric factorisation A = L L^T (A + shift I when shift > 0). False when A is not positive
  // definite (CHOLMOD reports a non-positive pivot); the object then holds no valid factor.
  bool factorize(const Eigen::SparseMatrix<double>& A, double shift = 0.0);
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;

 private:
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> llt_;
  bool analyzed_ = false;
  bool factored_ = false;
};

}  // namespace ff
