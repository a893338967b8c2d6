// Newton on C directly, else inside Eq. 8 and then outside it (capacity_stages.h): the crawl cut-off
// and its retry.
#include "formfinding/weights/capacity_stages.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "formfinding/io/project.h"
#include "formfinding/shell/self_supporting.h"

namespace {

// The study project's hard case: the dome's outline meshed coarsely (412 vertices), uniform load 1
// and a point load of 10 at vertex 200, plain Newton. The direct attempt from w = 0 converges. When it
// does not (forced below), the staged path: inside Eq. 8 the search crawls at once; with exact steps
// the outside stage from the cut-off point runs away to another stationary point of C (C is not
// convex outside Eq. 8); from the point where the crawl stalls at the boundary it converges in 7 steps.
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
  bool fail_direct = false;  // the direct attempt stopped after one step, so that the stages run
  const ff::CapacityNewton newton = [&](const Eigen::VectorXd& w0, const ff::CapacityOptions& o) {
    calls.emplace_back(o.enforce_dual_metric, o.max_boundary_crawl);
    ff::CapacityOptions run = o;
    if (fail_direct && calls.size() == 1) run.max_iterations = 1;
    const ff::CapacityResult r = ff::solveCapacityWeights(wt, targets, p.support, w0, run);
    total += r.iterations;
    return r;
  };
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(wt.numVertices());
  // Exact Newton steps (no factor reuse). The direct attempt converges: one unrestricted Newton.
  ff::CapacityOptions exact;
  exact.reuse_factor = false;
  const ff::StagedCapacity direct = ff::solveCapacityAcrossEq8(wt, newton, w0, exact);
  ASSERT_TRUE(direct.result.converged) << direct.result.message;
  EXPECT_EQ(direct.result.iterations, total);
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0], std::make_pair(false, 2));
  // Direct (failed), inside with the cut-off, outside (fails), inside crawling on, outside again
  // (converges): the same weights as the direct attempt's, the iterations of every stage.
  calls.clear();
  total = 0;
  fail_direct = true;
  const ff::StagedCapacity s = ff::solveCapacityAcrossEq8(wt, newton, w0, exact);
  ASSERT_TRUE(s.result.converged) << s.result.message;
  EXPECT_FALSE(s.outside_dual_metric);
  EXPECT_EQ(s.result.iterations, total);
  ASSERT_EQ(calls.size(), 5u);
  EXPECT_EQ(calls[0], std::make_pair(false, 2));
  EXPECT_EQ(calls[1], std::make_pair(true, 2));
  EXPECT_EQ(calls[2], std::make_pair(false, 2));
  EXPECT_EQ(calls[3], std::make_pair(true, 0));
  EXPECT_EQ(calls[4], std::make_pair(false, 2));
  const double scale = direct.result.weights.cwiseAbs().maxCoeff();
  EXPECT_LE((s.result.weights - direct.result.weights).cwiseAbs().maxCoeff(), 1e-12 * scale);
  // With the default inexact steps (factor reuse) the staged path converges too.
  calls.clear();
  total = 0;
  const ff::StagedCapacity inexact = ff::solveCapacityAcrossEq8(wt, newton, w0, {});
  ASSERT_TRUE(inexact.result.converged) << inexact.result.message;
  EXPECT_EQ(inexact.result.iterations, total);
  EXPECT_GE(calls.size(), 3u);
  EXPECT_LE((inexact.result.weights - direct.result.weights).cwiseAbs().maxCoeff(), 1e-12 * scale);
  // Outside only: one stage.
  calls.clear();
  fail_direct = false;
  ff::CapacityOptions outside;
  outside.enforce_dual_metric = false;
  ff::solveCapacityAcrossEq8(wt, newton, w0, outside);
  EXPECT_EQ(calls.size(), 1u);
}

}  // namespace
