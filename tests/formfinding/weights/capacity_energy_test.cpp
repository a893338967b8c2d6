// The capacity energy C (Eq. 16): gradient a* - target and Hessian 1/2 Delta^w by finite
// differences; the capacity solve recovers known weights (Theorem 13).
#include "formfinding/weights/capacity_energy.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "formfinding/weights/capacity_weights.h"
#include "formfinding/base/error.h"
#include "support/fixtures.h"
#include "support/random_weights.h"

namespace {

class CapacityOnFixtures : public ::testing::TestWithParam<fftest::FixtureMesh> {
 protected:
  void SetUp() override {
    name_ = GetParam().first;
    mesh_ = GetParam().second;
  }
  std::string name_;
  ff::TriMesh mesh_;
};

TEST_P(CapacityOnFixtures, GradientIsDualAreaMinusTargetByFiniteDifferences) {
  ff::WeightedTriangulation wt(mesh_);
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 11);
  const Eigen::VectorXd targets = wt.faceAreas().sum() / wt.numVertices() * Eigen::VectorXd::Ones(wt.numVertices());
  ff::CapacityEnergy C(wt, targets);
  const Eigen::VectorXd g = C.gradient(w);
  EXPECT_LT((g - (wt.dualAreas(w) - targets)).norm(), 1e-15 * g.norm() + 1e-300);
  // Central differences; C is a cubic polynomial in w, so the O(h^2) error is exactly
  // h^2/6 * C''' and a moderate step is accurate to round-off.
  const double scale = wt.edgeLengths().mean();
  const double step = 1e-4 * scale * scale;
  double max_err = 0;
  for (int i = 0; i < wt.numVertices(); ++i) {
    Eigen::VectorXd wp = w, wm = w;
    wp[i] += step;
    wm[i] -= step;
    const double fd = (C.value(wp) - C.value(wm)) / (2 * step);
    max_err = std::max(max_err, std::abs(fd - g[i]));
  }
  EXPECT_LT(max_err, 1e-6 * g.lpNorm<Eigen::Infinity>()) << name_;
}

TEST_P(CapacityOnFixtures, HessianIsHalfWeightedLaplacianByFiniteDifferences) {
  ff::WeightedTriangulation wt(mesh_);
  const int n = wt.numVertices();
  const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 12);
  ff::CapacityEnergy C(wt, Eigen::VectorXd::Zero(n));
  const Eigen::MatrixXd H = Eigen::MatrixXd(C.hessian(w));
  EXPECT_LT((H - 0.5 * Eigen::MatrixXd(wt.laplacian(w))).cwiseAbs().maxCoeff(), 1e-15 * H.cwiseAbs().maxCoeff());
  const double scale = wt.edgeLengths().mean();
  const double step = 1e-4 * scale * scale;
  Eigen::MatrixXd Hfd(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd wp = w, wm = w;
    wp[i] += step;
    wm[i] -= step;
    Hfd.col(i) = (C.gradient(wp) - C.gradient(wm)) / (2 * step);
  }
  EXPECT_LT((Hfd - H).cwiseAbs().maxCoeff(), 1e-6 * H.cwiseAbs().maxCoeff()) << name_;
}

TEST_P(CapacityOnFixtures, RoundTripRecoversWeightsUpToConstant) {
  ff::WeightedTriangulation wt(mesh_);
  for (int seed = 0; seed < 2; ++seed) {
    Eigen::VectorXd w0 = fftest::randomDualMetricWeights(wt, 20 + seed);
    w0.array() -= w0.mean();
    Eigen::VectorXd targets = wt.dualAreas(w0);
    // Theorem 13 wants the targets to sum to the area exactly; a* of w0 do so up to round-off.
    ff::CapacityResult r = ff::solveCapacityWeights(wt, targets);
    ASSERT_TRUE(r.converged) << name_ << ": " << r.message;
    EXPECT_LE(r.iterations, 20);
    EXPECT_NEAR(r.weights.mean(), 0.0, 1e-14);
    EXPECT_LT((r.weights - w0).lpNorm<Eigen::Infinity>(), 1e-9 * w0.lpNorm<Eigen::Infinity>()) << name_;
    EXPECT_LT(r.max_abs_area_error, 1e-12 * targets.maxCoeff());
  }
}

TEST_P(CapacityOnFixtures, FixedVerticesKeepTheirWeights) {
  ff::WeightedTriangulation wt(mesh_);
  const int n = wt.numVertices();
  Eigen::VectorXd w0 = fftest::randomDualMetricWeights(wt, 30);
  std::vector<bool> fixed(n, false);
  for (int v = 0; v < n; v += 5) fixed[v] = true;
  Eigen::VectorXd init = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n; ++v)
    if (fixed[v]) init[v] = w0[v];
  const Eigen::VectorXd targets = wt.dualAreas(w0);
  ff::CapacityResult r = ff::solveCapacityWeights(wt, targets, fixed, init);
  ASSERT_TRUE(r.converged) << name_ << ": " << r.message;
  EXPECT_LT((r.weights - w0).lpNorm<Eigen::Infinity>(), 1e-9 * w0.lpNorm<Eigen::Infinity>()) << name_;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, CapacityOnFixtures, ::testing::ValuesIn(fftest::fixtureMeshes()), fftest::fixtureName);

TEST(CapacityWeights, RefusesTargetsThatDoNotSumToTheArea) {
  auto mesh = fftest::fixtureMeshes()[0].second;
  ff::WeightedTriangulation wt(mesh);
  Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  targets[0] *= 1.01;
  try {
    ff::solveCapacityWeights(wt, targets);
    FAIL() << "expected an error";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("mesh area"), std::string::npos) << e.what();
  }
}

}  // namespace
