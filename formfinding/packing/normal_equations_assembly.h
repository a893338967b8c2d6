#pragma once
// Assembly of the Gauss-Newton normal equations g = J^T r and J^T J from residual blocks (a few
// residual rows that depend on a few unknowns each: a face, a quad), into a sparsity pattern that
// is built once from the blocks' unknowns: the lower triangle of J^T J plus its full diagonal
// (the form levenberg_marquardt.h takes). Every block has a fixed value slot for each pair of its
// unknowns, so assembling a step only adds into the value array (no triplets, no allocation), and
// the pattern, so CHOLMOD's symbolic analysis, is the same for every step.
// Blocks have at most 3 rows and 12 unknowns; a block's unknowns must be distinct.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>
#include <vector>

namespace ff {

// One residual block: r (rows entries), its Jacobian J (rows x unknowns) with respect to the
// unknowns idx[0..unknowns), and its contribution |r|^2 to F.
struct ResidualBlock {
  static constexpr int kMaxRows = 3;
  static constexpr int kMaxUnknowns = 12;
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, kMaxRows, kMaxUnknowns> J;
  int idx[kMaxUnknowns] = {};
  int rows = 0;
  int unknowns = 0;
  double value = 0;
};

class NormalEquationsAssembly {
 public:
  // n unknowns, `blocks` blocks; unknownsOf(b, idx) writes block b's unknowns into idx in the
  // order the block's Jacobian columns will have, and returns their number.
  using BlockUnknowns = std::function<int(int block, int* idx)>;
  NormalEquationsAssembly(int n, int blocks, const BlockUnknowns& unknownsOf);

  const Eigen::SparseMatrix<double>& pattern() const { return pattern_; }
  int numUnknowns() const { return static_cast<int>(pattern_.cols()); }
  // g += J_b^T r_b (g: n) and hessian += the values of J_b^T J_b (hessian: pattern().nonZeros()),
  // for block b whose unknowns are those given at construction.
  void add(int b, const ResidualBlock& block, Eigen::VectorXd& g, Eigen::VectorXd& hessian) const;

 private:
  Eigen::SparseMatrix<double> pattern_;
  std::vector<int> slot_begin_;  // per block, its first entry in slots_
  std::vector<int> slots_;       // value slot of each (a, b) with idx[a] >= idx[b], in assembly order
};

}  // namespace ff
