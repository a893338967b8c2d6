#pragma once
// Assembly of Delta^w = d0^T star_1 d0 (de Goes et al. 2014, §4.2) with a fixed sparsity pattern,
// so repeated assemblies (Newton iterations, GUI drags) only rewrite values: O(#E), no allocation.
//
// (Delta^w z)_i = sum_j star_ij (z_i - z_j): off-diagonals -star_ij, diagonal sum_j star_ij.
// Optionally restricted to a subset of vertices ("unknowns", e.g. the free vertices of a shell):
// row/column r of the reduced matrix is the vertex with unknown_index[v] = r (-1: not an unknown).
// Both triangles of the matrix are stored (CHOLMOD reads the lower one).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

namespace ff {

class LaplacianAssembler {
 public:
  // All #V vertices are unknowns.
  LaplacianAssembler(const Eigen::MatrixX2i& edges, int num_vertices);
  // Only vertices with unknown_index[v] >= 0 (indices 0..n-1, dense) are rows/columns.
  LaplacianAssembler(const Eigen::MatrixX2i& edges, const std::vector<int>& unknown_index);

  int size() const { return size_; }
  // Writes the (reduced) Laplacian of the per-edge stars into L, scaled by `scale`; L keeps its
  // pattern between calls.
  void assemble(const Eigen::VectorXd& stars, Eigen::SparseMatrix<double>& L, double scale = 1.0) const;
  // For the reduced system: rhs_r += scale * sum_{j not unknown} star_rj * value_j, the coupling of
  // each unknown to the prescribed values of its non-unknown neighbours.
  void addFixedCoupling(const Eigen::VectorXd& stars, const Eigen::VectorXd& values, Eigen::VectorXd& rhs,
                        double scale = 1.0) const;

 private:
  void build(const Eigen::MatrixX2i& edges, const std::vector<int>& unknown_index);
  int size_ = 0;
  Eigen::SparseMatrix<double> pattern_;
  // Per edge: value slots of (i,j), (j,i), (i,i), (j,j) in pattern_ (-1 when absent).
  std::vector<std::array<int, 4>> slots_;
  // Edges with exactly one unknown endpoint: (edge, unknown row, other vertex).
  std::vector<std::array<int, 3>> coupling_;
};

}  // namespace ff
