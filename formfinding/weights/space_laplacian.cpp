#include "formfinding/weights/space_laplacian.h"

#include <algorithm>
#include <string>
#include <utility>

#include "formfinding/base/error.h"

namespace ff {

namespace {

// d_e = b_i - b_j as (column, value) pairs sorted by column, exact zeros dropped.
void edgeDifference(const Eigen::SparseMatrix<double, Eigen::RowMajor>& rows, int i, int j,
                    std::vector<std::pair<int, double>>& d) {
  d.clear();
  for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, i); it; ++it)
    d.emplace_back(static_cast<int>(it.col()), it.value());
  for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, j); it; ++it)
    d.emplace_back(static_cast<int>(it.col()), -it.value());
  std::sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  size_t out = 0;
  for (size_t k = 0; k < d.size(); ++k) {
    if (out > 0 && d[out - 1].first == d[k].first)
      d[out - 1].second += d[k].second;
    else
      d[out++] = d[k];
  }
  d.resize(out);
  d.erase(std::remove_if(d.begin(), d.end(), [](const auto& p) { return p.second == 0; }), d.end());
}

}  // namespace

SpaceLaplacianAssembler::SpaceLaplacianAssembler(const Eigen::MatrixX2i& edges, const WeightSpace& space) {
  const int nv = space.numVertices(), nu = space.numUnknowns();
  if (edges.size() > 0 && (edges.minCoeff() < 0 || edges.maxCoeff() >= nv))
    throw Error("space Laplacian: an edge names a vertex outside the weight space's " + std::to_string(nv));
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = space.basis;
  std::vector<std::pair<int, double>> d;
  std::vector<Eigen::Triplet<double>> pairs;
  pairs.reserve(4 * edges.rows() + nu);
  for (int c = 0; c < nu; ++c) pairs.emplace_back(c, c, 0.0);
  edge_begin_.assign(edges.rows() + 1, 0);
  std::vector<double> coefficients;
  coefficients.reserve(4 * edges.rows());  // 4 per edge between two one-column vertices: not grown by doubling
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    edgeDifference(rows, edges(e, 0), edges(e, 1), d);
    for (const auto& [a, da] : d)
      for (const auto& [b, db] : d) {
        pairs.emplace_back(a, b, 0.0);
        coefficients.push_back(da * db);
      }
    edge_begin_[e + 1] = static_cast<int>(coefficients.size());
  }
  pattern_.resize(nu, nu);
  pattern_.setFromTriplets(pairs.begin(), pairs.end());
  pattern_.makeCompressed();
  slot_.resize(coefficients.size());
  for (size_t k = 0; k < coefficients.size(); ++k) {
    const Eigen::Triplet<double>& p = pairs[nu + k];
    const int* begin = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[p.col()];
    const int* end = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[p.col() + 1];
    slot_[k] = static_cast<int>(std::lower_bound(begin, end, p.row()) - pattern_.innerIndexPtr());
  }
  coefficient_ = std::move(coefficients);
}

void SpaceLaplacianAssembler::assemble(const Eigen::VectorXd& stars, Eigen::SparseMatrix<double>& L,
                                       double scale) const {
  if (L.rows() != pattern_.rows() || L.nonZeros() != pattern_.nonZeros() || !L.isCompressed()) L = pattern_;
  double* values = L.valuePtr();
  std::fill(values, values + L.nonZeros(), 0.0);
  for (size_t e = 0; e + 1 < edge_begin_.size(); ++e) {
    const double s = scale * stars[static_cast<Eigen::Index>(e)];
    for (int k = edge_begin_[e]; k < edge_begin_[e + 1]; ++k) values[slot_[k]] += s * coefficient_[k];
  }
}

}  // namespace ff
