#include "formfinding/shell/height_lift.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <string>

#include "formfinding/base/compensated_sum.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/laplacian.h"
#include "solver/conjugate_gradient.h"
#include "solver/sparse_cholesky.h"

namespace ff {

struct HeightLifter::Factor {
  Factor(const Eigen::MatrixX2i& edges, const std::vector<int>& unknown) : assembler(edges, unknown) {}
  LaplacianAssembler assembler;
  SparseCholesky cholesky;
  // Indefinite fallbacks (tension members); created on first need.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>> ldlt;
  std::unique_ptr<Eigen::SparseLU<Eigen::SparseMatrix<double>>> lu;
  enum class Kind { Cholesky, LDLT, LU } kind = Kind::Cholesky;
};

HeightLifter::HeightLifter(const Eigen::MatrixX2i& edges, const std::vector<bool>& support)
    : num_vertices_(static_cast<int>(support.size())), edges_(edges) {
  free_index_.assign(num_vertices_, -1);
  for (int v = 0; v < num_vertices_; ++v)
    if (!support[v]) {
      free_index_[v] = static_cast<int>(free_vertices_.size());
      free_vertices_.push_back(v);
    }
  if (free_vertices_.size() == support.size())
    throw Error("height lift: no vertex is a support; pin at least one vertex (e.g. \"supports\": \"boundary\")");
  for (Eigen::Index e = 0; e < edges.rows(); ++e)
    if (edges(e, 0) < 0 || edges(e, 1) < 0 || edges(e, 0) >= num_vertices_ || edges(e, 1) >= num_vertices_)
      throw Error("height lift: edge " + std::to_string(e) + " names a vertex outside the " +
                  std::to_string(num_vertices_) + " support flags");
  factor_ = std::make_unique<Factor>(edges_, free_index_);
}

HeightLifter::~HeightLifter() = default;

void HeightLifter::factorize(const Eigen::VectorXd& stars, bool reuse, const SparseCholesky* preconditioner) {
  if (stars.size() != edges_.rows())
    throw Error("height lift: expected one star per edge (" + std::to_string(edges_.rows()) + ")");
  if (!stars.allFinite()) throw Error("height lift: a star (dual length / length) is not finite");
  const bool keep = reuse && factored_ && positive_definite_ && factor_->kind == Factor::Kind::Cholesky &&
                    !free_vertices_.empty();
  stars_ = stars;
  factored_ = false;
  kept_factor_ = false;
  preconditioner_ = nullptr;
  if (free_vertices_.empty()) {
    factored_ = true;
    positive_definite_ = true;
    return;
  }
  factor_->assembler.assemble(stars, L_);
  if (preconditioner && preconditioner->factored() && preconditioner->samePattern(L_)) {
    preconditioner_ = preconditioner;
    factored_ = true;
    return;
  }
  if (keep) {
    kept_factor_ = true;
    factored_ = true;
    return;
  }
  factorNumeric();
}

void HeightLifter::releasePreconditioner() {
  if (!preconditioner_) return;
  preconditioner_ = nullptr;
  factored_ = false;
}

void HeightLifter::factorNumeric() const {
  ++factorizations_;
  kept_factor_ = false;
  preconditioner_ = nullptr;
  if (factor_->cholesky.factorize(L_)) {
    factor_->kind = Factor::Kind::Cholesky;
    positive_definite_ = true;
    factored_ = true;
    return;
  }
  positive_definite_ = false;
  if (!factor_->ldlt) {
    factor_->ldlt = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>>();
    factor_->ldlt->analyzePattern(L_);
  }
  factor_->ldlt->factorize(L_);
  if (factor_->ldlt->info() == Eigen::Success) {
    const Eigen::VectorXd d = factor_->ldlt->vectorD();
    const double scale = d.cwiseAbs().maxCoeff();
    if (scale > 0 && d.cwiseAbs().minCoeff() > 1e-13 * scale) {
      factor_->kind = Factor::Kind::LDLT;
      factored_ = true;
      return;
    }
  }
  if (!factor_->lu) {
    factor_->lu = std::make_unique<Eigen::SparseLU<Eigen::SparseMatrix<double>>>();
    factor_->lu->analyzePattern(L_);
  }
  factor_->lu->factorize(L_);
  if (factor_->lu->info() != Eigen::Success)
    throw Error("height lift: the Laplacian of the free vertices is singular (a group of free vertices "
                "is not connected to any support, or the dual lengths cancel); add supports");
  factor_->kind = Factor::Kind::LU;
  factored_ = true;
}

Eigen::VectorXd HeightLifter::solveFactored(const Eigen::VectorXd& b) const {
  if (kept_factor_ || preconditioner_) {
    Eigen::VectorXd x;
    const SparseCholesky& M = preconditioner_ ? *preconditioner_ : factor_->cholesky;
    const ConjugateGradientResult cg = preconditionedConjugateGradient(L_, M, b, 1e-14, 40, x, true);
    cg_iterations_ += cg.iterations;
    if (cg.converged && x.allFinite()) return x;
    factorNumeric();  // too far from the kept factor, or not positive definite: factorise L_ itself
  }
  switch (factor_->kind) {
    case Factor::Kind::Cholesky: return factor_->cholesky.solve(b);
    case Factor::Kind::LDLT: return factor_->ldlt->solve(b);
    case Factor::Kind::LU: return factor_->lu->solve(b);
  }
  return {};
}

Eigen::VectorXd HeightLifter::freeResidual(const Eigen::VectorXd& loads, const Eigen::VectorXd& z) const {
  std::vector<CompensatedSum> sums(free_vertices_.size());
  for (Eigen::Index e = 0; e < edges_.rows(); ++e) {
    const int i = edges_(e, 0), j = edges_(e, 1);
    if (free_index_[i] >= 0) sums[free_index_[i]].addProductOfDifference(stars_[e], z[i], z[j]);
    if (free_index_[j] >= 0) sums[free_index_[j]].addProductOfDifference(stars_[e], z[j], z[i]);
  }
  Eigen::VectorXd r(numFree());
  for (int k = 0; k < numFree(); ++k) {
    sums[k].add(-loads[free_vertices_[k]]);
    r[k] = -sums[k].value();
  }
  return r;
}

void HeightLifter::refine(const Eigen::VectorXd& loads, Eigen::VectorXd& z) const {
  if (!factored_) throw Error("height lift: refine() called before factorize()");
  if (loads.size() != num_vertices_ || z.size() != num_vertices_)
    throw Error("height lift: loads and heights need one entry per vertex (" + std::to_string(num_vertices_) + ")");
  if (free_vertices_.empty()) return;
  Eigen::VectorXd r = freeResidual(loads, z);
  double size = r.cwiseAbs().maxCoeff();
  for (int step = 0; step < 3 && size > 0; ++step) {
    const Eigen::VectorXd correction = solveFactored(r);
    if (!correction.allFinite()) return;
    Eigen::VectorXd trial = z;
    for (int k = 0; k < numFree(); ++k) trial[free_vertices_[k]] += correction[k];
    const Eigen::VectorXd r_trial = freeResidual(loads, trial);
    const double size_trial = r_trial.cwiseAbs().maxCoeff();
    if (!(size_trial < size)) return;
    z.swap(trial);
    r = r_trial;
    size = size_trial;
  }
}

Eigen::VectorXd HeightLifter::solve(const Eigen::VectorXd& loads, const Eigen::VectorXd& support_height) const {
  if (!factored_) throw Error("height lift: solve() called before factorize()");
  if (loads.size() != num_vertices_ || support_height.size() != num_vertices_)
    throw Error("height lift: loads and support heights need one entry per vertex (" +
                std::to_string(num_vertices_) + ")");
  Eigen::VectorXd z = support_height;
  if (free_vertices_.empty()) return z;
  const int n = numFree();
  Eigen::VectorXd rhs(n);
  for (int r = 0; r < n; ++r) rhs[r] = loads[free_vertices_[r]];
  factor_->assembler.addFixedCoupling(stars_, support_height, rhs);
  Eigen::VectorXd zf = solveFactored(rhs);
  if (!zf.allFinite()) throw Error("height lift: the solve produced non-finite heights (singular system)");
  // One step of iterative refinement with the same factor: the residual of Eq. 25 drops from a
  // multiple of eps * |forces| to round-off of the loads (shells whose members carry 100x the load).
  const Eigen::VectorXd correction = solveFactored(rhs - L_ * zf);
  if (correction.allFinite()) zf += correction;
  for (int r = 0; r < n; ++r) z[free_vertices_[r]] = zf[r];
  refine(loads, z);
  return z;
}

Eigen::VectorXd liftHeights(const Eigen::MatrixX2i& edges, const Eigen::VectorXd& stars, const Eigen::VectorXd& loads,
                            const std::vector<bool>& support, const Eigen::VectorXd& support_height) {
  HeightLifter lifter(edges, support);
  lifter.factorize(stars);
  return lifter.solve(loads, support_height);
}

}  // namespace ff
