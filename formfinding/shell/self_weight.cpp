#include "formfinding/shell/self_weight.h"

#include <algorithm>
#include <cmath>

#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

Eigen::VectorXd selfWeightLoads(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const SelfWeight& sw) {
  Eigen::VectorXd loads = Eigen::VectorXd::Zero(X.rows());
  if (!sw.enabled()) return loads;
  const double wpa = sw.density * sw.thickness;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = X.row(F(f, 0)), b = X.row(F(f, 1)), c = X.row(F(f, 2));
    const double area = triangleArea(a, b, c);
    for (int k = 0; k < 3; ++k) loads[F(f, k)] += wpa * area / 3;
  }
  return loads;
}

HeightChange heightChange(const Eigen::VectorXd& z, const Eigen::VectorXd& z_prev, double lowest_support) {
  double range = 0;
  for (Eigen::Index v = 0; v < z.size(); ++v) range = std::max(range, std::abs(z[v] - lowest_support));
  HeightChange c;
  c.max_change = (z - z_prev).cwiseAbs().maxCoeff();
  c.scale = std::max(range, 1e-300);
  return c;
}

}  // namespace ff
