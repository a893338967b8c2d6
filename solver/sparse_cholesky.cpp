#include "solver/sparse_cholesky.h"

#include <algorithm>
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

namespace {

// The pattern of A as compressed column starts and row indices (A may be uncompressed).
void patternOf(const Eigen::SparseMatrix<double>& A, std::vector<int>& outer, std::vector<int>& inner) {
  outer.assign(1, 0);
  outer.reserve(A.outerSize() + 1);
  inner.clear();
  inner.reserve(A.nonZeros());
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it) inner.push_back(static_cast<int>(it.row()));
    outer.push_back(static_cast<int>(inner.size()));
  }
}

}  // namespace

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  llt_->analyzePattern(A);
  analyzed_ = true;
  factored_ = false;
  ++analyses_;
  rows_ = A.rows();
  patternOf(A, outer_, inner_);
}

bool SparseCholesky::samePattern(const Eigen::SparseMatrix<double>& A) const {
  if (!analyzed_ || A.rows() != rows_ || A.outerSize() + 1 != static_cast<Eigen::Index>(outer_.size())) return false;
  if (A.isCompressed())
    return A.nonZeros() == static_cast<Eigen::Index>(inner_.size()) &&
           std::equal(outer_.begin(), outer_.end(), A.outerIndexPtr()) &&
           std::equal(inner_.begin(), inner_.end(), A.innerIndexPtr());
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    int k = outer_[c];
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it, ++k)
      if (k >= outer_[c + 1] || inner_[k] != it.row()) return false;
    if (k != outer_[c + 1]) return false;
  }
  return true;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A, double shift) {
  if (!samePattern(A)) analyze(A);
  ++factorizations_;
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
