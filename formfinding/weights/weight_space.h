#pragma once
// The weights a solve may choose: an affine space w = offset + basis * u of the #V vertex weights,
// with #U unknowns u. Supports are rows of zeros with offset 0 (w = 0); a free interior vertex is a
// column of its own (w_i = u_k); a free chain (free_chains.h) shares a few columns among its
// vertices so that every w in the space closes the chain's dual cells.
//
// Sizes: offset #V, basis #V x #U (sparse, column-major). Units: weights in length^2; the
// coordinates u are in whatever unit their columns give (length^2 for vertex columns).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace ff {

struct WeightSpace {
  Eigen::VectorXd offset;                // #V
  Eigen::SparseMatrix<double> basis;     // #V x #U

  int numVertices() const { return static_cast<int>(offset.size()); }
  int numUnknowns() const { return static_cast<int>(basis.cols()); }
  Eigen::VectorXd weights(const Eigen::VectorXd& u) const { return offset + basis * u; }
  // The coordinates of the point of the space nearest to w (least squares; exact when w is in it).
  // Throws ff::Error when w has the wrong size.
  Eigen::VectorXd coordinates(const Eigen::VectorXd& w) const;
  // #V flags: has_row, the vertex has a non-zero row in the basis (the space does not hold its
  // weight); own_column, its row is one entry in a column that has no other (a free vertex).
  void vertexRoles(std::vector<bool>& has_row, std::vector<bool>& own_column) const;

  // Every vertex free but the fixed ones, which keep their value in `fixed_values` (#V; empty: 0).
  static WeightSpace allBut(const std::vector<bool>& fixed, const Eigen::VectorXd& fixed_values = {});
};

}  // namespace ff
