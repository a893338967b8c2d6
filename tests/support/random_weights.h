#pragma once
// Random weights inside the dual metric polytope (Eq. 8): w_i = s * m_i * U(-1, 1) with m_i the
// smallest squared incident edge length, so |w_i - w_j| <= 2 s l_ij^2 <= l_ij^2 for s <= 1/2.
#include <Eigen/Core>
#include <algorithm>
#include <random>

#include "formfinding/mesh/weighted_triangulation.h"

namespace fftest {

inline Eigen::VectorXd randomDualMetricWeights(const ff::WeightedTriangulation& wt, unsigned seed, double s = 0.3) {
  const int n = wt.numVertices();
  Eigen::VectorXd m = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  for (int e = 0; e < wt.numEdges(); ++e) {
    const double l2 = wt.edgeLengths()[e] * wt.edgeLengths()[e];
    m[wt.edges()(e, 0)] = std::min(m[wt.edges()(e, 0)], l2);
    m[wt.edges()(e, 1)] = std::min(m[wt.edges()(e, 1)], l2);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w[i] = s * m[i] * u(rng);
  return w;
}

}  // namespace fftest
