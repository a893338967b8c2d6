#include "formfinding/mesh/laplacian.h"

#include <algorithm>
#include <numeric>

namespace ff {

LaplacianAssembler::LaplacianAssembler(const Eigen::MatrixX2i& edges, int num_vertices) {
  std::vector<int> all(num_vertices);
  std::iota(all.begin(), all.end(), 0);
  build(edges, all);
}

LaplacianAssembler::LaplacianAssembler(const Eigen::MatrixX2i& edges, const std::vector<int>& unknown_index) {
  build(edges, unknown_index);
}

void LaplacianAssembler::build(const Eigen::MatrixX2i& edges, const std::vector<int>& unknown_index) {
  size_ = 0;
  for (int r : unknown_index) size_ = std::max(size_, r + 1);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(2 * edges.rows() + size_);  // the diagonal and both entries of each interior edge
  for (int r = 0; r < size_; ++r) t.emplace_back(r, r, 0.0);
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    const int ri = unknown_index[edges(e, 0)], rj = unknown_index[edges(e, 1)];
    if (ri >= 0 && rj >= 0) {
      t.emplace_back(ri, rj, 0.0);
      t.emplace_back(rj, ri, 0.0);
    }
  }
  pattern_.resize(size_, size_);
  pattern_.setFromTriplets(t.begin(), t.end());
  pattern_.makeCompressed();

  auto slot = [&](int r, int c) -> int {
    if (r < 0 || c < 0) return -1;
    const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c];
    const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[c + 1];
    const int* it = std::lower_bound(begin, end, r);
    return static_cast<int>(it - pattern_.innerIndexPtr());
  };
  slots_.resize(edges.rows());
  coupling_.clear();
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    const int ri = unknown_index[edges(e, 0)], rj = unknown_index[edges(e, 1)];
    slots_[e] = {ri >= 0 && rj >= 0 ? slot(ri, rj) : -1, ri >= 0 && rj >= 0 ? slot(rj, ri) : -1, slot(ri, ri),
                 slot(rj, rj)};
    if (ri >= 0 && rj < 0) coupling_.push_back({static_cast<int>(e), ri, edges(e, 1)});
    if (rj >= 0 && ri < 0) coupling_.push_back({static_cast<int>(e), rj, edges(e, 0)});
  }
}

void LaplacianAssembler::assemble(const Eigen::VectorXd& stars, Eigen::SparseMatrix<double>& L, double scale) const {
  if (L.rows() != size_ || L.nonZeros() != pattern_.nonZeros() || !L.isCompressed()) L = pattern_;
  double* values = L.valuePtr();
  std::fill(values, values + L.nonZeros(), 0.0);
  for (size_t e = 0; e < slots_.size(); ++e) {
    const double s = scale * stars[e];
    const auto& sl = slots_[e];
    if (sl[0] >= 0) values[sl[0]] -= s;
    if (sl[1] >= 0) values[sl[1]] -= s;
    if (sl[2] >= 0) values[sl[2]] += s;
    if (sl[3] >= 0) values[sl[3]] += s;
  }
}

void LaplacianAssembler::addFixedCoupling(const Eigen::VectorXd& stars, const Eigen::VectorXd& values,
                                          Eigen::VectorXd& rhs, double scale) const {
  for (const auto& c : coupling_) rhs[c[1]] += scale * stars[c[0]] * values[c[2]];
}

}  // namespace ff
