// Invariants of the weighted triangulation (de Goes et al. 2014, §2-§4) on the fixture meshes.
#include "formfinding/mesh/weighted_triangulation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

#include "support/fixtures.h"
#include "support/random_weights.h"

namespace {

using ff::WeightedTriangulation;

class WeightedTriangulationOnFixtures : public ::testing::TestWithParam<fftest::FixtureMesh> {
 protected:
  void SetUp() override {
    name_ = GetParam().first;
    mesh_ = GetParam().second;
  }
  bool planar() const {
    const Eigen::MatrixX3d X = ff::vertexMatrix(mesh_);
    return X.col(2).maxCoeff() - X.col(2).minCoeff() == 0.0;
  }
  std::string name_;
  ff::TriMesh mesh_;
};

TEST(WeightedTriangulation, WorkedExampleOfDesignNotes) {
  // x_i=(0,0), x_j=(1,0), x_k=(0,1), w=(0,0,w): c = (1/2, (1-w)/2), h_jki = (1-w)/2.
  Eigen::MatrixX3d V(3, 3);
  V << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  Eigen::MatrixX3i F(1, 3);
  F << 0, 1, 2;
  WeightedTriangulation wt(ff::buildMesh(V, F));
  const double w = 0.3;
  Eigen::VectorXd weights(3);
  weights << 0, 0, w;
  const Eigen::MatrixX3d c = wt.dualVertices(weights);
  EXPECT_NEAR(c(0, 0), 0.5, 1e-15);
  EXPECT_NEAR(c(0, 1), (1 - w) / 2, 1e-15);
  // Edge ij = (0,1) is opposite corner 2 (vertex k).
  ASSERT_EQ(wt.faces()(0, 2), 2);
  EXPECT_NEAR(wt.heights(weights)(0, 2), (1 - w) / 2, 1e-15);
}

TEST_P(WeightedTriangulationOnFixtures, LaplacianSymmetricWithConstantKernel) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 7);
  const Eigen::SparseMatrix<double> L = wt.laplacian(w);
  const Eigen::SparseMatrix<double> Lt = L.transpose();
  EXPECT_LT((L - Lt).norm(), 1e-14 * L.norm()) << name_;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(wt.numVertices());
  EXPECT_LT((L * ones).lpNorm<Eigen::Infinity>(), 1e-12 * L.diagonal().maxCoeff()) << name_;
}

TEST_P(WeightedTriangulationOnFixtures, ZeroWeightsGiveCotanLaplacian) {
  WeightedTriangulation wt(mesh_);
  const int n = wt.numVertices();
  // Independent cotan Laplacian from positions: L_ij = -1/2 (cot a + cot b).
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixX3d X = ff::vertexMatrix(mesh_);
  const Eigen::MatrixX3i F = ff::faceMatrix(mesh_);
  for (int f = 0; f < F.rows(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int o = F(f, c), i = F(f, (c + 1) % 3), j = F(f, (c + 2) % 3);
      const Eigen::Vector3d u = X.row(i) - X.row(o), v = X.row(j) - X.row(o);
      const double cot = u.dot(v) / u.cross(v).norm();
      C(i, j) -= 0.5 * cot;
      C(j, i) -= 0.5 * cot;
      C(i, i) += 0.5 * cot;
      C(j, j) += 0.5 * cot;
    }
  const Eigen::MatrixXd L = Eigen::MatrixXd(wt.laplacian(Eigen::VectorXd::Zero(n)));
  EXPECT_LT((L - C).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff()) << name_;
  // Constant weights are the same as zero weights.
  const Eigen::MatrixXd Lc = Eigen::MatrixXd(wt.laplacian(Eigen::VectorXd::Constant(n, 3.7)));
  EXPECT_LT((Lc - C).cwiseAbs().maxCoeff(), 1e-12 * C.cwiseAbs().maxCoeff()) << name_;
}

TEST_P(WeightedTriangulationOnFixtures, PositiveSemidefiniteUnderDualMetric) {
  WeightedTriangulation wt(mesh_);
  for (int seed = 0; seed < 3; ++seed) {
    const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 100 + seed);
    ASSERT_TRUE(wt.satisfiesDualMetric(w));
    const Eigen::MatrixXd L = Eigen::MatrixXd(wt.laplacian(w));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(L, Eigen::EigenvaluesOnly);
    EXPECT_GE(eig.eigenvalues().minCoeff(), -1e-10) << name_ << " seed " << seed;
  }
}

TEST_P(WeightedTriangulationOnFixtures, DualAreasSumToMeshArea) {
  WeightedTriangulation wt(mesh_);
  for (int seed = 0; seed < 3; ++seed) {
    const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 200 + seed);
    EXPECT_NEAR(wt.dualAreas(w).sum(), ff::meshArea(mesh_), 1e-12 * ff::meshArea(mesh_)) << name_;
  }
}

TEST_P(WeightedTriangulationOnFixtures, DualVerticesEq1AgreesWithEq6) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 3);
  const Eigen::MatrixX3d c6 = wt.dualVertices(w), c1 = wt.dualVerticesFromGradient(w);
  EXPECT_LT((c6 - c1).cwiseAbs().maxCoeff(), 1e-12) << name_;
}

TEST_P(WeightedTriangulationOnFixtures, DualVerticesHaveEqualPowerDistanceAndGivenHeights) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 4);
  const Eigen::MatrixX3d c = wt.dualVertices(w);
  const Eigen::MatrixX3d h = wt.heights(w);
  const auto& X = wt.positions();
  for (int f = 0; f < wt.numFaces(); ++f) {
    const Eigen::Vector3d cf = c.row(f).transpose();
    double pd[3];
    for (int k = 0; k < 3; ++k) pd[k] = (cf - X.row(wt.faces()(f, k)).transpose()).squaredNorm() - w[wt.faces()(f, k)];
    EXPECT_NEAR(pd[0], pd[1], 1e-11);
    EXPECT_NEAR(pd[0], pd[2], 1e-11);
    for (int k = 0; k < 3; ++k) {
      // Signed distance to the opposite edge, positive towards corner k.
      const Eigen::Vector3d a = X.row(wt.faces()(f, (k + 1) % 3)).transpose();
      const Eigen::Vector3d b = X.row(wt.faces()(f, (k + 2) % 3)).transpose();
      const Eigen::Vector3d o = X.row(wt.faces()(f, k)).transpose();
      const Eigen::Vector3d e = (b - a).normalized();
      Eigen::Vector3d toward = (o - a) - (o - a).dot(e) * e;
      toward.normalize();
      EXPECT_NEAR((cf - a).dot(toward), h(f, k), 1e-11);
    }
  }
}

TEST_P(WeightedTriangulationOnFixtures, Proposition1DualEdgesOrthogonalToPrimal) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 5);
  const Eigen::MatrixX3d c = wt.dualVertices(w);
  const auto& X = wt.positions();
  const Eigen::VectorXd d = wt.edgeSplits(w);
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int e = wt.faceEdges()(f, k);
      const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
      const Eigen::Vector3d xi = X.row(i).transpose(), eij = X.row(j).transpose() - xi;
      const double l = eij.norm();
      // Prop. 1: c_ijk projects onto edge ij at c_ij = x_i + (l^2 + w_i - w_j) / (2 l^2) e_ij, so
      // the projection's signed distance from x_i is d_ij (Eq. 2) from both adjacent triangles.
      const double t = (c.row(f).transpose() - xi).dot(eij) / l;
      EXPECT_NEAR(t, (l * l + w[i] - w[j]) / (2 * l), 1e-11 * l);
      EXPECT_NEAR(t, d[e], 1e-11 * l);
    }
}

TEST_P(WeightedTriangulationOnFixtures, LinearPrecisionOnPlanarMeshes) {
  if (!planar()) GTEST_SKIP() << "linear precision holds on flat domains";
  WeightedTriangulation wt(mesh_);
  for (int seed = 0; seed < 3; ++seed) {
    // Any weights, not only those satisfying Eq. 8.
    Eigen::VectorXd w = 3.0 * fftest::randomDualMetricWeights(wt, 300 + seed);
    const Eigen::SparseMatrix<double> L = wt.laplacian(w);
    const Eigen::MatrixXd LX = L * wt.positions();
    for (int v = 0; v < wt.numVertices(); ++v)
      if (!wt.isBoundaryVertex()[v]) EXPECT_LT(LX.row(v).norm(), 1e-12) << name_ << " vertex " << v;
  }
}

TEST_P(WeightedTriangulationOnFixtures, DualLengthJacobianIsExact) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 6);
  const Eigen::SparseMatrix<double> J = wt.dualLengthJacobian();
  const Eigen::VectorXd l0 = wt.dualLengths(Eigen::VectorXd::Zero(wt.numVertices()));
  EXPECT_LT((l0 + J * w - wt.dualLengths(w)).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST_P(WeightedTriangulationOnFixtures, DualSegmentsJoinDualVerticesOrthogonallyToTheirEdges) {
  WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 7);
  const WeightedTriangulation::DualSegments s = wt.dualSegments(w);
  ASSERT_EQ(s.from.rows(), wt.numEdges());
  ASSERT_EQ(s.to.rows(), wt.numEdges());
  const Eigen::MatrixX3d c = wt.dualVertices(w);
  const Eigen::VectorXd d = wt.edgeSplits(w), lstar = wt.dualLengths(w);
  const auto& X = wt.positions();
  // The faces of each edge, lower-numbered first.
  std::vector<std::vector<int>> faces_of(wt.numEdges());
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) faces_of[wt.faceEdges()(f, k)].push_back(f);
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const Eigen::Vector3d xi = X.row(i).transpose(), eij = X.row(j).transpose() - xi;
    const double l = eij.norm();
    const Eigen::Vector3d from = s.from.row(e).transpose(), to = s.to.row(e).transpose();
    ASSERT_FALSE(faces_of[e].empty());
    EXPECT_EQ(from, Eigen::Vector3d(c.row(faces_of[e][0]).transpose())) << name_ << " edge " << e;
    if (wt.isBoundaryEdge()[e]) {
      ASSERT_EQ(faces_of[e].size(), 1u);
      // The power point: on the edge, at d_ij from x_i.
      EXPECT_LT((to - xi).cross(eij).norm(), 1e-12 * l * l) << name_ << " edge " << e;
      EXPECT_NEAR((to - xi).dot(eij) / l, d[e], 1e-12 * l) << name_ << " edge " << e;
    } else {
      ASSERT_EQ(faces_of[e].size(), 2u);
      EXPECT_EQ(to, Eigen::Vector3d(c.row(faces_of[e][1]).transpose())) << name_ << " edge " << e;
    }
    // Prop. 1: orthogonal to the primal edge.
    EXPECT_NEAR((to - from).dot(eij) / l, 0.0, 1e-11 * l) << name_ << " edge " << e;
    // Its length is |l*| in the plane, and on a boundary edge of any surface.
    if (planar() || wt.isBoundaryEdge()[e]) EXPECT_NEAR((to - from).norm(), std::abs(lstar[e]), 1e-11 * l) << name_;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, WeightedTriangulationOnFixtures, ::testing::ValuesIn(fftest::fixtureMeshes()),
                         fftest::fixtureName);

}  // namespace
