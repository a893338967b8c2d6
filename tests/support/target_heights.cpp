#include "support/target_heights.h"

#include <algorithm>
#include <cmath>

namespace fftest {

namespace {
double radiusSquared(const ff::TriMesh& plan, ff::TriMesh::VertexHandle v) {
  const auto& p = plan.point(v);
  return p[0] * p[0] + p[1] * p[1];
}
}  // namespace

Eigen::VectorXd paraboloid(const ff::TriMesh& plan, double radius, double rise) {
  Eigen::VectorXd z(plan.n_vertices());
  for (auto v : plan.vertices()) z[v.idx()] = rise * std::max(0.0, 1 - radiusSquared(plan, v) / (radius * radius));
  return z;
}

Eigen::VectorXd hemisphere(const ff::TriMesh& plan, double radius) {
  Eigen::VectorXd z(plan.n_vertices());
  for (auto v : plan.vertices()) z[v.idx()] = std::sqrt(std::max(0.0, radius * radius - radiusSquared(plan, v)));
  return z;
}

}  // namespace fftest
