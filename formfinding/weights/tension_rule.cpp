#include "formfinding/weights/tension_rule.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ff {

TensionEdges findTensionEdges(const Eigen::MatrixX2i& edges, const Eigen::VectorXd& dual_lengths,
                              const std::vector<bool>& fixed, double mean_edge_length) {
  const double allowance = tensionAllowance(mean_edge_length);
  TensionEdges t;
  t.min_dual_length = std::numeric_limits<double>::infinity();
  for (Eigen::Index e = 0; e < edges.rows(); ++e) {
    if (fixed[edges(e, 0)] && fixed[edges(e, 1)]) continue;
    t.min_dual_length = std::min(t.min_dual_length, dual_lengths[e]);
    if (isNegativeDualLength(dual_lengths[e], allowance)) t.edges.push_back(static_cast<int>(e));
  }
  if (!std::isfinite(t.min_dual_length)) t.min_dual_length = 0;
  return t;
}

}  // namespace ff
