#include "formfinding/weights/weight_space.h"

#include <Eigen/SparseCholesky>
#include <string>

#include "formfinding/base/error.h"

namespace ff {

Eigen::VectorXd WeightSpace::coordinates(const Eigen::VectorXd& w) const {
  if (w.size() != offset.size())
    throw Error("weight space: " + std::to_string(w.size()) + " weights for " + std::to_string(offset.size()) +
                " vertices");
  if (basis.cols() == 0) return Eigen::VectorXd();
  const Eigen::SparseMatrix<double> normal = basis.transpose() * basis;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(normal);
  if (ldlt.info() != Eigen::Success) throw Error("weight space: its basis is rank deficient");
  return ldlt.solve(basis.transpose() * (w - offset));
}

void WeightSpace::vertexRoles(std::vector<bool>& has_row, std::vector<bool>& own_column) const {
  const int nv = numVertices();
  std::vector<int> row_entries(nv, 0), column_of(nv, -1), column_entries(numUnknowns(), 0);
  for (int c = 0; c < basis.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(basis, c); it; ++it) {
      if (it.value() == 0) continue;
      ++row_entries[it.row()];
      ++column_entries[c];
      column_of[it.row()] = c;
    }
  has_row.assign(nv, false);
  own_column.assign(nv, false);
  for (int v = 0; v < nv; ++v) {
    has_row[v] = row_entries[v] > 0;
    own_column[v] = row_entries[v] == 1 && column_entries[column_of[v]] == 1;
  }
}

WeightSpace WeightSpace::allBut(const std::vector<bool>& fixed, const Eigen::VectorXd& fixed_values) {
  const int nv = static_cast<int>(fixed.size());
  if (fixed_values.size() != 0 && fixed_values.size() != nv)
    throw Error("weight space: " + std::to_string(fixed_values.size()) + " fixed values for " + std::to_string(nv) +
                " vertices");
  WeightSpace s;
  s.offset = Eigen::VectorXd::Zero(nv);
  std::vector<Eigen::Triplet<double>> entries;
  int k = 0;
  for (int v = 0; v < nv; ++v) {
    if (fixed[v]) {
      if (fixed_values.size()) s.offset[v] = fixed_values[v];
    } else {
      entries.emplace_back(v, k++, 1.0);
    }
  }
  s.basis.resize(nv, k);
  s.basis.setFromTriplets(entries.begin(), entries.end());
  return s;
}

}  // namespace ff
