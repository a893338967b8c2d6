// The weighted circumcentre of one triangle (Eq. 6): the design notes' worked example, equal
// power distance |c - x_p|^2 - w_p to the three corners, the circumcentre at zero weights, and
// the same value with automatic-differentiation scalars, whose derivatives match finite differences.
#include "formfinding/packing/weighted_circumcenter.h"

#include <gtest/gtest.h>

#include <unsupported/Eigen/AutoDiff>

#include <random>

namespace {

using ff::weightedCircumcenterOffset;

Eigen::Vector3d offset(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj, const Eigen::Vector3d& xk,
                       const Eigen::Vector3d& w) {
  const Eigen::Vector3d a = xj - xi, b = xk - xi, N = a.cross(b);
  return weightedCircumcenterOffset(a, b, N, N.squaredNorm(), w[0], w[1], w[2]);
}

TEST(WeightedCircumcenter, WorkedExampleOfDesignNotes) {
  // x_i=(0,0), x_j=(1,0), x_k=(0,1), w=(0,0,w): c = (1/2, (1-w)/2).
  const Eigen::Vector3d u = offset({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0.3});
  EXPECT_NEAR(u[0], 0.5, 1e-15);
  EXPECT_NEAR(u[1], 0.35, 1e-15);
  EXPECT_EQ(u[2], 0.0);
}

TEST(WeightedCircumcenter, EqualPowerDistanceToTheCornersInTheTrianglesPlane) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1, 1), weight(-0.1, 0.1);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector3d x[3], w;
    for (auto& p : x) p = {coord(rng), coord(rng), coord(rng)};
    for (int c = 0; c < 3; ++c) w[c] = weight(rng);
    const Eigen::Vector3d a = x[1] - x[0], b = x[2] - x[0], N = a.cross(b);
    const Eigen::Vector3d c = x[0] + offset(x[0], x[1], x[2], w);
    const double power0 = (c - x[0]).squaredNorm() - w[0];
    const double scale = a.squaredNorm() + b.squaredNorm();
    for (int p = 1; p < 3; ++p) EXPECT_NEAR((c - x[p]).squaredNorm() - w[p], power0, 1e-10 * scale) << trial;
    EXPECT_NEAR((c - x[0]).dot(N), 0.0, 1e-12 * scale * N.norm()) << trial;  // in the plane
    // Zero weights: the circumcentre, equally far from the three corners.
    const Eigen::Vector3d o = x[0] + offset(x[0], x[1], x[2], Eigen::Vector3d::Zero());
    EXPECT_NEAR((o - x[1]).norm(), (o - x[0]).norm(), 1e-10 * std::sqrt(scale)) << trial;
    EXPECT_NEAR((o - x[2]).norm(), (o - x[0]).norm(), 1e-10 * std::sqrt(scale)) << trial;
  }
}

TEST(WeightedCircumcenter, AutoDiffValuesAndDerivatives) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 9, 1>>;
  using Vec = Eigen::Matrix<AD, 3, 1>;
  Eigen::Vector3d x[3] = {{0.1, -0.2, 0.3}, {1.2, 0.1, -0.1}, {0.3, 0.9, 0.4}};
  const Eigen::Vector3d w(0.01, -0.02, 0.03);
  Vec xa[3];
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) xa[c][d] = AD(x[c][d], 9, 3 * c + d);
  const Vec a = xa[1] - xa[0], b = xa[2] - xa[0], N = a.cross(b);
  const Vec u = weightedCircumcenterOffset(a, b, N, N.squaredNorm(), w[0], w[1], w[2]);
  const Eigen::Vector3d expected = offset(x[0], x[1], x[2], w);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(u[d].value(), expected[d], 1e-15) << d;
  const double eps = 1e-6;
  for (int c = 0; c < 3; ++c)
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d xp[3] = {x[0], x[1], x[2]}, xm[3] = {x[0], x[1], x[2]};
      xp[c][d] += eps;
      xm[c][d] -= eps;
      const Eigen::Vector3d fd = (offset(xp[0], xp[1], xp[2], w) - offset(xm[0], xm[1], xm[2], w)) / (2 * eps);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(u[k].derivatives()[3 * c + d], fd[k], 1e-8) << c << d << k;
    }
}

}  // namespace
