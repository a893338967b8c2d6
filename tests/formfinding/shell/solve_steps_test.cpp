// The named steps of the solve besides the weights: the stress scale for a rise (rise.h), the
// self-weight loads and their settle measure (self_weight.h), the verdict (solve_verdict.h), and
// the enums its failures and progress are told by (solve_failure.h, solve_progress.h).
#include <gtest/gtest.h>

#include <algorithm>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/height_lift.h"
#include "formfinding/shell/rise.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/shell/solve_verdict.h"
#include "formfinding/weights/capacity_weights.h"
#include "support/fixtures.h"

namespace {

TEST(SolveFailure, NamesRoundTrip) {
  for (auto f : {ff::SolveFailure::None, ff::SolveFailure::IterationLimit, ff::SolveFailure::LineSearch,
                 ff::SolveFailure::Ipopt, ff::SolveFailure::Tension, ff::SolveFailure::Equilibrium,
                 ff::SolveFailure::SelfWeight})
    EXPECT_EQ(ff::parseSolveFailure(ff::toString(f)), f) << ff::toString(f);
  EXPECT_STREQ(ff::toString(ff::SolveFailure::None), "");
  EXPECT_STREQ(ff::toString(ff::SolveFailure::IterationLimit), "iteration_limit");
  EXPECT_STREQ(ff::toString(ff::SolveFailure::SelfWeight), "self_weight");
  EXPECT_THROW(ff::parseSolveFailure("iteration limit"), ff::Error);
}

TEST(SolveStage, NamesRoundTrip) {
  for (auto s : {ff::SolveStage::Weights, ff::SolveStage::Flips, ff::SolveStage::Ipopt, ff::SolveStage::SelfWeight})
    EXPECT_EQ(ff::parseSolveStage(ff::toString(s)), s) << ff::toString(s);
  EXPECT_STREQ(ff::toString(ff::SolveStage::SelfWeight), "self weight");
  EXPECT_THROW(ff::parseSolveStage("heights"), ff::Error);
}

TEST(Rise, StressScaleMeetsTheRiseExactlyAndScalesTheLoadPart) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(6));
  const int nv = wt.numVertices();
  const std::vector<bool> support = wt.isBoundaryVertex();
  const Eigen::VectorXd loads = Eigen::VectorXd::Ones(nv);
  const ff::CapacityResult cr = ff::solveCapacityWeights(wt, wt.dualAreas(Eigen::VectorXd::Zero(nv)), support);
  ASSERT_TRUE(cr.converged);
  ff::HeightLifter lifter(wt.edges(), support);
  lifter.factorize(wt.dualLengths(cr.weights).cwiseQuotient(wt.edgeLengths()));
  Eigen::VectorXd support_height = Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (support[v]) support_height[v] = 0.5;  // all supports at 0.5
  const Eigen::VectorXd z1 = lifter.solve(loads, support_height);
  for (double rise : {0.25, 1.0, 3.0}) {
    const ff::RiseLift r = ff::liftToRise(lifter, loads, support_height, 0.5, rise);
    EXPECT_NEAR(r.heights.maxCoeff() - 0.5, rise, 1e-12 * rise);
    // Supports equal: z = 0.5 + (z1 - 0.5) / s, so s = (max z1 - 0.5) / rise.
    EXPECT_NEAR(r.stress_scale, (z1.maxCoeff() - 0.5) / rise, 1e-12 * r.stress_scale);
    for (int v = 0; v < nv; ++v) EXPECT_NEAR(r.heights[v], 0.5 + (z1[v] - 0.5) / r.stress_scale, 1e-12);
  }
  const int first_support = static_cast<int>(std::find(support.begin(), support.end(), true) - support.begin());
  support_height[first_support] = 10;  // a support above the rise
  EXPECT_THROW(ff::liftToRise(lifter, loads, support_height, 0.5, 1.0), ff::Error);
}

TEST(SelfWeight, LoadsAreAThirdOfTheIncidentAreasAndChangeIsRelative) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(4));
  const Eigen::VectorXd loads = ff::selfWeightLoads(wt.positions(), wt.faces(), {24.0, 0.1});
  EXPECT_NEAR(loads.sum(), 24.0 * 0.1 * wt.faceAreas().sum(), 1e-12 * loads.sum());
  EXPECT_EQ(ff::selfWeightLoads(wt.positions(), wt.faces(), {24.0, 0}).cwiseAbs().maxCoeff(), 0);
  Eigen::VectorXd z(3), z_prev(3);
  z << 1, 2, 4;
  z_prev << 1, 2.5, 4;
  const ff::HeightChange c = ff::heightChange(z, z_prev, 1.0);
  EXPECT_EQ(c.max_change, 0.5);
  EXPECT_EQ(c.scale, 3.0);
  EXPECT_TRUE(c.settled(0.5 / 3.0 + 1e-12));
  EXPECT_FALSE(c.settled(0.1));
  EXPECT_EQ(c.relative(), 0.5 / 3.0);
}

ff::SelfSupportingResult figures(ff::CompressionMethod method, double residual, int tension_edges) {
  ff::SelfSupportingResult R;
  R.method = method;
  R.equilibrium_residual = residual;
  R.tension_edges = tension_edges;
  return R;
}

TEST(SolveVerdict, AWeightFailureIsTheOneReason) {
  ff::SelfSupportingResult R = figures(ff::CompressionMethod::Ipopt, 1.0, 5);
  ff::SolveVerdictInput in;
  in.weight_failure = ff::SolveFailure::LineSearch;
  in.weight_failure_message = "Newton on C did not converge";
  in.self_weight_settled = false;
  in.equilibrium_tolerance = 1e-9;
  ff::judgeSelfSupporting(R, in);
  EXPECT_FALSE(R.converged);
  EXPECT_EQ(R.failure, ff::SolveFailure::LineSearch);
  EXPECT_EQ(R.message.rfind("Newton on C did not converge", 0), 0u) << R.message;
  EXPECT_EQ(R.message.find("tension"), std::string::npos) << R.message;
}

TEST(SolveVerdict, TheFirstFailedCheckClassifies) {
  ff::SolveVerdictInput in;
  in.equilibrium_tolerance = 1e-9;
  in.max_self_weight_iterations = 7;
  {
    ff::SelfSupportingResult R = figures(ff::CompressionMethod::Flips, 1e-3, 2);
    ff::judgeSelfSupporting(R, in);
    EXPECT_EQ(R.failure, ff::SolveFailure::Equilibrium);
    EXPECT_NE(R.message.find("2 edge(s) have negative dual lengths"), std::string::npos) << R.message;
  }
  {
    ff::SelfSupportingResult R = figures(ff::CompressionMethod::Ipopt, 1e-12, 2);
    ff::judgeSelfSupporting(R, in);
    EXPECT_EQ(R.failure, ff::SolveFailure::Tension);
  }
  {
    ff::SolveVerdictInput sw = in;
    sw.self_weight_settled = false;
    ff::SelfSupportingResult R = figures(ff::CompressionMethod::Newton, 1e-12, 2);
    ff::judgeSelfSupporting(R, sw);
    EXPECT_EQ(R.failure, ff::SolveFailure::SelfWeight);
    EXPECT_EQ(R.message, "self weight did not settle in 7 iterations");
  }
}

TEST(SolveVerdict, ConvergedSummaries) {
  ff::SolveVerdictInput in;
  in.equilibrium_tolerance = 1e-9;
  ff::SelfSupportingResult newton = figures(ff::CompressionMethod::Newton, 2.5e-15, 3);
  ff::judgeSelfSupporting(newton, in);
  EXPECT_TRUE(newton.converged);
  EXPECT_EQ(newton.failure, ff::SolveFailure::None);
  EXPECT_EQ(newton.message, "in equilibrium (residual 2.5e-15), 3 tension edge(s)");
  ff::SelfSupportingResult ipopt = figures(ff::CompressionMethod::Ipopt, 2.5e-15, 0);
  ff::judgeSelfSupporting(ipopt, in);
  EXPECT_EQ(ipopt.message, "in equilibrium (residual 2.5e-15), compression-only");
}

}  // namespace
