// The tension rule (tension_rule.h): a free endpoint and l* below -kTensionTolerance x mean edge length.
#include "formfinding/weights/tension_rule.h"

#include <gtest/gtest.h>

namespace {

TEST(TensionRule, AllowanceIsRelativeToTheMeanEdgeLength) {
  EXPECT_EQ(ff::tensionAllowance(2.0), 2.0 * ff::kTensionTolerance);
  const double a = ff::tensionAllowance(1.0);
  EXPECT_FALSE(ff::isNegativeDualLength(-0.5 * a, a));  // a zero member
  EXPECT_FALSE(ff::isNegativeDualLength(-a, a));        // at the allowance: not yet
  EXPECT_TRUE(ff::isNegativeDualLength(-2 * a, a));
  EXPECT_FALSE(ff::isTensionEdge(-1.0, false, a));      // both endpoints supports: no member
  EXPECT_TRUE(ff::isTensionEdge(-1.0, true, a));
  EXPECT_FALSE(ff::isTensionEdge(0.0, true, a));
}

TEST(TensionRule, FindsTheTensionEdgesAndTheSmallestDualLength) {
  Eigen::MatrixX2i edges(4, 2);
  edges << 0, 1, 1, 2, 2, 3, 0, 3;
  const std::vector<bool> fixed = {true, false, true, true};
  Eigen::VectorXd l(4);
  l << -0.5, 0.2, -1.0, -1e-14;  // edge 2 (2-3) and edge 3 (0-3) join supports only
  const ff::TensionEdges t = ff::findTensionEdges(edges, l, fixed, 1.0);
  ASSERT_EQ(t.edges.size(), 1u);
  EXPECT_EQ(t.edges[0], 0);
  EXPECT_EQ(t.min_dual_length, -0.5);
  const ff::TensionEdges none = ff::findTensionEdges(edges, l, std::vector<bool>(4, true), 1.0);
  EXPECT_TRUE(none.edges.empty());
  EXPECT_EQ(none.min_dual_length, 0);
}

}  // namespace
