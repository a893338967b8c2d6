#include "formfinding/mesh/mesh_geometry.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "formfinding/base/error.h"

namespace ff {

Eigen::VectorXd faceAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Eigen::VectorXd areas(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) areas[f] = 0.5 * faceNormal(V, F, f).norm();
  return areas;
}

double minimumAngleDegrees(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  double smallest = 180;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = V.row(F(f, (c + 1) % 3)) - V.row(F(f, c));
      const Eigen::Vector3d w = V.row(F(f, (c + 2) % 3)) - V.row(F(f, c));
      smallest = std::min(smallest, vectorAngle(u, w) * 180.0 / M_PI);
    }
  return smallest;
}

Eigen::MatrixX3d vertexNormals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F) {
  Eigen::MatrixX3d N = Eigen::MatrixX3d::Zero(V.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2))};
    const Eigen::Vector3d n = triangleNormal(p[0], p[1], p[2]);
    const double len = n.norm();
    if (!(len > 0)) continue;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d u = (p[(c + 1) % 3] - p[c]).normalized();
      const Eigen::Vector3d v = (p[(c + 2) % 3] - p[c]).normalized();
      N.row(F(f, c)) += (vectorAngle(u, v) / len) * n.transpose();
    }
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double len = N.row(i).norm();
    if (!(len > 1e-12))
      throw Error("vertex " + std::to_string(i) +
                  " has no normal (unused, or its faces fold back onto each other): repair the mesh");
    N.row(i) /= len;
  }
  return N;
}

}  // namespace ff
