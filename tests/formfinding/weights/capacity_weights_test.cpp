// The capacity solve's stopping test: one error, printed and tested, and the round-off floor.
#include "formfinding/weights/capacity_weights.h"

#include <gtest/gtest.h>

#include <vector>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/fixtures.h"
#include "support/random_weights.h"

namespace {

// Targets a*(w0) of random dual-metric weights, the boundary fixed at w0.
struct Case {
  ff::WeightedTriangulation wt{fftest::delaunayDisk(8)};
  Eigen::VectorXd w0, targets, initial;
  std::vector<bool> fixed;
  Case() {
    w0 = fftest::randomDualMetricWeights(wt, 7);
    targets = wt.dualAreas(w0);
    fixed = wt.isBoundaryVertex();
    initial = Eigen::VectorXd::Zero(wt.numVertices());
    for (int v = 0; v < wt.numVertices(); ++v)
      if (fixed[v]) initial[v] = w0[v];
  }
  double meanFreeTarget() const {
    double s = 0;
    int n = 0;
    for (int v = 0; v < wt.numVertices(); ++v)
      if (!fixed[v]) s += targets[v], ++n;
    return s / n;
  }
};

TEST(CapacityWeights, ProgressPrintsTheErrorThatTheStoppingTestBounds) {
  const Case c;
  std::vector<double> printed;
  const auto r = ff::solveCapacityWeights(c.wt, c.targets, c.fixed, c.initial, {}, [&](const ff::NewtonIterate& it) {
    printed.push_back(it.gradient_norm);
    return true;
  });
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_FALSE(printed.empty());
  EXPECT_EQ(printed.back(), r.error);
  EXPECT_LE(r.error, ff::CapacityOptions{}.relative_tolerance);
  EXPECT_GT(printed.front(), 1e3 * r.error);
  // The error is max |a* - target| over the free vertices on the scale of the mean target.
  EXPECT_NEAR(r.error, r.max_abs_area_error / c.meanFreeTarget(), 1e-3 * r.error + 1e-300);
  EXPECT_FALSE(r.at_roundoff);
}

TEST(CapacityWeights, StopsAtTheRoundOffFloorInsteadOfIteratingOn) {
  const Case c;
  ff::CapacityOptions unreachable;
  unreachable.relative_tolerance = 1e-19;  // far below what double precision a* can meet
  unreachable.roundoff_factor = 1e6;       // the floor: 1e-13
  unreachable.max_iterations = 40;
  const auto r = ff::solveCapacityWeights(c.wt, c.targets, c.fixed, c.initial, unreachable);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.at_roundoff);
  EXPECT_LE(r.error, 1e-13);
  EXPECT_LE(r.iterations, 12);
  EXPECT_LT((r.weights - c.w0).lpNorm<Eigen::Infinity>(), 1e-9 * c.w0.lpNorm<Eigen::Infinity>());
  // Without a floor above the tolerance the same solve runs into its limit or a stalled search.
  unreachable.roundoff_factor = 1;
  const auto plain = ff::solveCapacityWeights(c.wt, c.targets, c.fixed, c.initial, unreachable);
  EXPECT_FALSE(plain.converged);
  EXPECT_FALSE(plain.at_roundoff);
  unreachable.roundoff_factor = 0.5;
  EXPECT_THROW(unreachable.validate(), ff::Error);
}

}  // namespace
