// Newton on C inside Eq. 8, then outside it (capacity_stages.h): the crawl cut-off and its retry.
#include "formfinding/weights/capacity_stages.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "formfinding/io/project.h"
#include "formfinding/shell/self_supporting.h"

namespace {

// The study project's hard case: the dome's outline meshed coarsely (412 vertices), uniform load 1
// and a point load of 10 at vertex 200, plain Newton. Inside Eq. 8 the search crawls at once; the
// outside stage from the cut-off point runs away to another stationary point of C (C is not convex
// outside Eq. 8); from the point where the crawl stalls at the boundary it converges in 7 steps.
ff::ShellProblem pointLoadedDome() {
  const nlohmann::json j = {{"plan", {{"outline", "outline.json"}, {"max_edge", 0.6}}},
                            {"supports", "boundary"},
                            {"loads", {{"uniform", 1.0}, {"point_loads", {{{"vertex", 200}, {"load", 10.0}}}}}},
                            {"H", "auto"},
                            {"method", "newton"}};
  return ff::buildShellProblem(ff::parseProject(j, std::string(FF_SOURCE_DIR) + "/projects/dome"));
}

TEST(CapacityStages, AnOutsideStageThatFailsFromTheCutOffPointIsRetriedFromTheBoundary) {
  const ff::ShellProblem p = pointLoadedDome();
  const auto r = ff::solveSelfSupporting(p);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_LE(r.equilibrium_residual, 1e-12);
  EXPECT_LT(r.capacity_residual, 1e-10);
}

TEST(CapacityStages, EachStageSeesItsOptionsAndTheIterationsAdd) {
  const ff::ShellProblem p = pointLoadedDome();
  const ff::WeightedTriangulation wt(p.plan);
  Eigen::VectorXd targets = Eigen::VectorXd::Zero(wt.numVertices());
  const double H = ff::automaticH(p.plan, p.loads, p.support);
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!p.support[v]) targets[v] = p.loads[v] / H;
  std::vector<std::pair<bool, int>> calls;  // (enforce_dual_metric, max_boundary_crawl) of each stage
  int total = 0;
  const ff::CapacityNewton newton = [&](const Eigen::VectorXd& w0, const ff::CapacityOptions& o) {
    calls.emplace_back(o.enforce_dual_metric, o.max_boundary_crawl);
    const ff::CapacityResult r = ff::solveCapacityWeights(wt, targets, p.support, w0, o);
    total += r.iterations;
    return r;
  };
  // Exact Newton steps (no factor reuse): the path through all four stages.
  ff::CapacityOptions exact;
  exact.reuse_factor = false;
  const ff::StagedCapacity s = ff::solveCapacityAcrossEq8(wt, newton, Eigen::VectorXd::Zero(wt.numVertices()), exact);
  ASSERT_TRUE(s.result.converged) << s.result.message;
  EXPECT_FALSE(s.outside_dual_metric);
  EXPECT_EQ(s.result.iterations, total);
  // Inside with the cut-off, outside (fails), inside crawling on, outside again (converges).
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls[0], std::make_pair(true, 2));
  EXPECT_EQ(calls[1], std::make_pair(false, 2));
  EXPECT_EQ(calls[2], std::make_pair(true, 0));
  EXPECT_EQ(calls[3], std::make_pair(false, 2));
  // With the default inexact steps (factor reuse) the outside stage converges from the cut-off point.
  calls.clear();
  total = 0;
  const ff::StagedCapacity inexact = ff::solveCapacityAcrossEq8(wt, newton, Eigen::VectorXd::Zero(wt.numVertices()), {});
  ASSERT_TRUE(inexact.result.converged) << inexact.result.message;
  EXPECT_EQ(inexact.result.iterations, total);
  EXPECT_GE(calls.size(), 2u);
  // Outside only: one stage.
  calls.clear();
  ff::CapacityOptions outside;
  outside.enforce_dual_metric = false;
  ff::solveCapacityAcrossEq8(wt, newton, Eigen::VectorXd::Zero(wt.numVertices()), outside);
  EXPECT_EQ(calls.size(), 1u);
}

}  // namespace
