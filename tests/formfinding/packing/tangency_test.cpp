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

}  // namespace
