// Well-centred meshes (§6.2): S_b minimised over weights and positions moves dual vertices into
// their triangles; the counts and the dual-vertex test are checked against closed forms.
#include "formfinding/packing/well_centering.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "formfinding/packing/incircle_energy.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

TEST(WellCentering, OffCenteredCountMatchesObtuseTrianglesAndPlanarBarycentrics) {
  // With w = 0 the dual vertex is the circumcentre: outside exactly for obtuse triangles.
  Eigen::MatrixX3d X(4, 3);
  X << 0, 0, 0, 1, 0, 0, 0.5, 0.2, 0, 0.5, -0.8, 0;  // face 0 obtuse at vertex 2, face 1 acute
  Eigen::MatrixX3i F(2, 3);
  F << 0, 1, 2, 1, 0, 3;
  EXPECT_EQ(ff::countOffCenteredFaces(X, F, Eigen::VectorXd::Zero(4)), 1);
  // For random weights, compare with 2D barycentric coordinates of the dual vertices (Eq. 6).
  const ff::MeshTopology topo = ff::MeshTopology::fromMesh(ff::buildMesh(X, F));
  const ff::IncircleEnergy e(topo, ff::TriangleCenter::Barycenter, ff::TriangleWeighting::CurrentArea, {});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  int seen_inside = 0, seen_outside = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd w(4);
    for (int i = 0; i < 4; ++i) w[i] = u(rng);
    const Eigen::MatrixX3d C = e.dualVertices(X, w);
    int outside = 0;
    for (int f = 0; f < 2; ++f) {
      Eigen::Matrix2d A;
      A.col(0) = (X.row(F(f, 1)) - X.row(F(f, 0))).head<2>().transpose();
      A.col(1) = (X.row(F(f, 2)) - X.row(F(f, 0))).head<2>().transpose();
      const Eigen::Vector2d l = A.inverse() * (C.row(f) - X.row(F(f, 0))).head<2>().transpose();
      outside += (l.minCoeff() < 0 || l.sum() > 1);
    }
    EXPECT_EQ(ff::countOffCenteredFaces(X, F, w), outside);
    seen_inside += outside < 2;
    seen_outside += outside > 0;
  }
  EXPECT_GT(seen_inside, 0);
  EXPECT_GT(seen_outside, 0);
}

TEST(WellCentering, BadCapBecomesWellCentredOnItsSurface) {
  const ff::TriMesh reference = fftest::sphericalCap(24, 1.0);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::sphericalCap(6, 1.0), 0.3, 9);
  ff::PackingOptions o;
  const ff::WellCenteringResult r = ff::wellCenterMesh(start, reference, o);
  EXPECT_GT(r.outside_circumcentric, 0);
  // (weights alone need not reduce the count: S_b is an L2 measure; the paper's Fig. 5 shows
  // weights-only results still off-centred)
  EXPECT_LT(r.outside_after, r.outside_circumcentric);
  EXPECT_EQ(r.outside_after, 0) << r.optimization.message;
  EXPECT_EQ(r.optimization.folded_faces, 0);
  EXPECT_LT(r.optimization.hausdorff, 1e-3);
  EXPECT_GT(r.optimization.min_angle_deg, 5.0);
  // Optimal weights of the result are a stationary point of S_b in w (Eq. 28).
  const ff::MeshTopology topo = ff::MeshTopology::fromMesh(r.optimization.mesh);
  const Eigen::MatrixX3d X = ff::vertexMatrix(r.optimization.mesh);
  const ff::IncircleEnergy e(topo, ff::TriangleCenter::Barycenter, ff::TriangleWeighting::CurrentArea, {});
  ff::OptimalWeights solver(e);
  const Eigen::VectorXd w = solver.solve(X);
  EXPECT_LT(e.weightGradient(X, w).norm(), 1e-9 * (1 + e.weightGradient(X, Eigen::VectorXd::Zero(X.rows())).norm()));
}

TEST(WellCentering, EnergyDecreases) {
  const ff::TriMesh reference = fftest::icosphere(4);
  const ff::TriMesh start = fftest::slideOnUnitSphere(fftest::icosphere(2), 0.3, 2);
  const ff::WellCenteringResult r = ff::wellCenterMesh(start, reference);
  ASSERT_FALSE(r.optimization.history.empty());
  EXPECT_LE(r.optimization.history.back().energy, r.optimization.history.front().energy * (1 + 1e-12));
  EXPECT_LE(r.outside_after, r.outside_circumcentric);
  EXPECT_EQ(r.optimization.folded_faces, 0);
}

}  // namespace
