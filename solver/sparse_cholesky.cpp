#include "solver/sparse_cholesky.h"

#include <stdexcept>

namespace ff {

SparseCholesky::SparseCholesky()
    : llt_(std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>()) {
  // A failed factorisation is an answer (not positive definite), reported through info():
  // keep CHOLMOD from printing warnings to the user's terminal.
  llt_->cholmod().print = 0;
  llt_->cholmod().error_handler = nullptr;
}
SparseCholesky::~SparseCholesky() = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  llt_->analyzePattern(A);
  analyzed_ = true;
  factored_ = false;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A, double shift) {
  if (!analyzed_) analyze(A);
  llt_->setShift(shift);
  llt_->factorize(A);
  factored_ = llt_->info() == Eigen::Success;
  return factored_;
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& b) const {
  if (!factored_) throw std::logic_error("SparseCholesky::solve without a valid factorisation");
  return llt_->solve(b);
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  if (!factored_) throw std::logic_error("SparseCholesky::solve without a valid factorisation");
  return llt_->solve(B);
}

}  // namespace ff
