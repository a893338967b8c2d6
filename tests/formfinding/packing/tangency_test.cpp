// The weight-independent tangency measure (DESIGN.md, §6.3): zero exactly on incircle packings,
// radii recovered, invariant under similarity transforms, and agreeing with S_i at the optimal
// weights (the measure needs no weights, the energy does: both vanish together).
#include "formfinding/packing/tangency.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "formfinding/packing/incircle_energy.h"
#include "tests/formfinding/packing/packing_meshes.h"

namespace {

TEST(Tangency, ZeroOnEquilateralGridWithHalfEdgeRadii) {
  const ff::TriMesh m = fftest::equilateralGrid(6, 5);
  const ff::TangencyMeasure t = ff::measureTangency(m);
  EXPECT_LT(t.max, 1e-14);
  EXPECT_NEAR(t.mean_edge_length, 1.0, 1e-14);
  for (Eigen::Index v = 0; v < t.radius.size(); ++v) EXPECT_NEAR(t.radius[v], 0.5, 1e-14);
}

TEST(Tangency, ZeroOnAPlanarPackingOfRandomRadiiAndRecoversThem) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  std::vector<double> r(30);
  for (double& x : r) x = u(rng);
  const ff::TriMesh m = fftest::packedStrip(r);
  const ff::TangencyMeasure t = ff::measureTangency(m);
  EXPECT_LT(t.max, 1e-14);
  for (size_t v = 0; v < r.size(); ++v) EXPECT_NEAR(t.radius[v], r[v], 1e-13);
}

TEST(Tangency, InvariantUnderSimilarityAndPositiveOnABadMesh) {
  const ff::TriMesh m = fftest::slideOnUnitSphere(fftest::icosphere(2), 0.2, 4);
  const ff::TangencyMeasure t = ff::measureTangency(m);
  EXPECT_GT(t.max, 1e-2);
  EXPECT_GT(t.max, t.rms);
  Eigen::MatrixX3d X = ff::vertexMatrix(m);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X = ((X * R.transpose()) * 3.5).rowwise() + Eigen::RowVector3d(1, -2, 5);
  const ff::TangencyMeasure s = ff::measureTangency(X, ff::faceMatrix(m));
  EXPECT_NEAR(s.max, t.max, 1e-12);
  EXPECT_NEAR(s.rms, t.rms, 1e-12);
  EXPECT_NEAR(s.radius[3], 3.5 * t.radius[3], 1e-12);
}

TEST(Tangency, VanishesTogetherWithTheIncircleEnergyAtOptimalWeights) {
  // The measure takes no weights; S_i(x, w) depends on them. On a packing S_i(x, w*) = 0, on a
  // perturbed packing both are positive, and S_i at any other w is larger than at w*.
  std::vector<double> r = {0.4, 0.6, 0.3, 0.5, 0.45, 0.7, 0.25, 0.55, 0.5};
  ff::TriMesh m = fftest::packedStrip(r);
  for (int perturbed = 0; perturbed < 2; ++perturbed) {
    if (perturbed) {
      auto p = m.point(m.vertex_handle(4));
      m.set_point(m.vertex_handle(4), p + OpenMesh::Vec3d(0.03, -0.02, 0));
    }
    const ff::MeshTopology topo = ff::MeshTopology::fromMesh(m);
    const Eigen::MatrixX3d X = ff::vertexMatrix(m);
    const ff::IncircleEnergy e(topo, ff::TriangleCenter::Incenter, ff::TriangleWeighting::CurrentArea, {});
    ff::OptimalWeights ws(e);
    const Eigen::VectorXd w = ws.solve(X);
    const double s = e.value(X, w);
    const double tmax = ff::measureTangency(m).max;
    if (!perturbed) {
      EXPECT_LT(s, 1e-28);
      EXPECT_LT(tmax, 1e-14);
    } else {
      EXPECT_GT(s, 1e-10);
      EXPECT_GT(tmax, 1e-3);
    }
    EXPECT_LE(s, e.value(X, w + Eigen::VectorXd::LinSpaced(X.rows(), 0, 0.01)));
  }
}

// The point where the incircle (centre o) touches the line through a and b: the foot of o on it.
Eigen::Vector3d touchPoint(const Eigen::Vector3d& o, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d u = (b - a).normalized();
  return a + (o - a).dot(u) * u;
}

TEST(Incircles, TouchEverySideAtTheTangentLengthsOnACurvedMesh) {
  const ff::TriMesh m = fftest::slideOnUnitSphere(fftest::icosphere(2), 0.2, 4);
  const Eigen::MatrixX3d X = ff::vertexMatrix(m);
  const Eigen::MatrixX3i F = ff::faceMatrix(m);
  const ff::Incircles c = ff::faceIncircles(X, F);
  ASSERT_EQ(c.centre.rows(), F.rows());
  ASSERT_EQ(c.radius.size(), F.rows());
  ASSERT_EQ(c.normal.rows(), F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d p[3] = {X.row(F(f, 0)), X.row(F(f, 1)), X.row(F(f, 2))};
    const Eigen::Vector3d o = c.centre.row(f), n = c.normal.row(f);
    const Eigen::Vector3d cross = (p[1] - p[0]).cross(p[2] - p[0]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-14);
    EXPECT_NEAR(n.dot(cross), cross.norm(), 1e-14);   // oriented as the corners
    EXPECT_NEAR((o - p[0]).dot(n), 0.0, 1e-14);        // in the face's plane
    double l[3];  // l[k]: the side opposite corner k
    for (int k = 0; k < 3; ++k) l[k] = (p[(k + 2) % 3] - p[(k + 1) % 3]).norm();
    const double s = 0.5 * (l[0] + l[1] + l[2]);
    EXPECT_NEAR(c.radius[f], cross.norm() / (2 * s), 1e-15);  // 2 area / perimeter
    for (int k = 0; k < 3; ++k) {
      // Side from corner k to corner k+1: touched at distance r from o, t_k = s - l_k from corner k.
      const Eigen::Vector3d a = p[k], b = p[(k + 1) % 3];
      const Eigen::Vector3d touch = touchPoint(o, a, b);
      EXPECT_NEAR((touch - o).norm(), c.radius[f], 1e-13) << "face " << f;
      EXPECT_NEAR((touch - a).norm(), s - l[k], 1e-13) << "face " << f;
      EXPECT_GT((touch - a).dot(b - a), 0.0);  // between the corners: inside the triangle
      EXPECT_GT((b - touch).dot(b - a), 0.0);
    }
  }
}

TEST(Incircles, OfAPackingTouchAcrossEveryInteriorEdge) {
  const std::vector<double> r = {0.4, 0.6, 0.3, 0.5, 0.45, 0.7, 0.25, 0.55, 0.5};
  const ff::TriMesh m = fftest::packedStrip(r);
  const Eigen::MatrixX3d X = ff::vertexMatrix(m);
  const ff::Incircles c = ff::faceIncircles(X, ff::faceMatrix(m));
  int shared = 0;
  for (auto e : m.edges()) {
    if (m.is_boundary(e)) continue;
    const auto h = m.halfedge_handle(e, 0);
    const int f = m.face_handle(h).idx(), g = m.face_handle(m.opposite_halfedge_handle(h)).idx();
    const Eigen::Vector3d a = X.row(m.from_vertex_handle(h).idx()), b = X.row(m.to_vertex_handle(h).idx());
    EXPECT_LT((touchPoint(c.centre.row(f), a, b) - touchPoint(c.centre.row(g), a, b)).norm(), 1e-13);
    ++shared;
  }
  EXPECT_GT(shared, 5);
}

TEST(Incircles, DegenerateFaceHasRadiusAndNormalZero) {
  Eigen::MatrixX3d X(4, 3);
  X << 0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i F(3, 3);
  F << 0, 1, 2,  // collinear
      0, 0, 0,   // one point
      0, 1, 3;
  const ff::Incircles c = ff::faceIncircles(X, F);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(c.radius[f], 0.0);
    EXPECT_EQ(c.normal.row(f).norm(), 0.0);
    EXPECT_LT((c.centre.row(f) - (X.row(F(f, 0)) + X.row(F(f, 1)) + X.row(F(f, 2))) / 3).norm(), 1e-15);
  }
  EXPECT_NEAR(c.radius[2], 1.0 / (2 + std::sqrt(2.0)), 1e-15);  // right isosceles triangle, legs 1
  EXPECT_EQ(c.normal.row(2), Eigen::RowVector3d(0, 0, 1));
}

}  // namespace
