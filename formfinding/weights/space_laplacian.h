#pragma once
// The Laplacian Delta^w = d0^T star_1 d0 (de Goes et al. 2014, §4.2) in the coordinates u of a
// weight space w = offset + B u (weight_space.h): B^T Delta^w B, assembled with a fixed sparsity
// pattern, so repeated assemblies (Newton iterations) only rewrite values: O(#E), no allocation.
//
// Per edge e = (i, j) with star s_e: B^T Delta^w B = sum_e s_e d_e d_e^T with d_e = b_i - b_j, b_i the
// row i of B (a free vertex has one entry, a support none, a free chain's vertex one to three). When
// B selects vertices (WeightSpace::allBut), this is the free-free block of Delta^w, entry for entry
// the same floating-point values as LaplacianAssembler's reduced matrix (laplacian.h).
// Sizes: stars #E (the plan's edges), the result #U x #U, both triangles stored (CHOLMOD reads one).
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "formfinding/weights/weight_space.h"

namespace ff {

class SpaceLaplacianAssembler {
 public:
  // edges: #E x 2 vertex indices below space.numVertices(). The space's basis is read once here.
  SpaceLaplacianAssembler(const Eigen::MatrixX2i& edges, const WeightSpace& space);

  int size() const { return static_cast<int>(pattern_.rows()); }
  // Writes scale * B^T Delta^w B of the per-edge stars into L; L keeps its pattern between calls.
  void assemble(const Eigen::VectorXd& stars, Eigen::SparseMatrix<double>& L, double scale = 1.0) const;

 private:
  Eigen::SparseMatrix<double> pattern_;  // every column's diagonal, and the pairs some d_e d_e^T touches
  std::vector<int> edge_begin_;          // #E + 1: edge e's entries are [edge_begin_[e], edge_begin_[e+1])
  std::vector<int> slot_;                // value index in pattern_
  std::vector<double> coefficient_;      // (d_e)_a (d_e)_b of that slot
};

}  // namespace ff
