// The weight step of the solve (weight_step.h): each method through solveWeights gives the weights
// solveSelfSupporting lifts, a solver that fails returns its failure as values (weight_failure.h
// words them), and a cancel throws.
#include "formfinding/shell/weight_step.h"

#include <gtest/gtest.h>

#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/weight_failure.h"
#include "support/fixtures.h"

namespace {

struct Case {
  ff::TriMesh plan;
  Eigen::VectorXd loads, targets;
  std::vector<bool> support;
  double H = 0;
};

Case uniformCase(const ff::TriMesh& plan) {
  Case c;
  c.plan = plan;
  const ff::WeightedTriangulation wt(plan);
  c.loads = Eigen::VectorXd::Zero(wt.numVertices());
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int k = 0; k < 3; ++k) c.loads[wt.faces()(f, k)] += wt.faceAreas()[f] / 3;
  c.support = wt.isBoundaryVertex();
  c.H = ff::automaticH(plan, c.loads, c.support);
  c.targets = ff::capacityTargets(c.loads, c.support, c.H);
  return c;
}

TEST(WeightStep, CapacityTargetsAreLoadOverHAtFreeVertices) {
  const Case c = uniformCase(fftest::delaunayDisk(4));
  for (int v = 0; v < c.loads.size(); ++v) EXPECT_EQ(c.targets[v], c.support[v] ? 0.0 : c.loads[v] / c.H);
}

TEST(WeightStep, EachMethodGivesTheWeightsTheSolveLifts) {
  const Case c = uniformCase(fftest::obtuseWithHole());
  for (auto method : {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    const ff::WeightStep step = ff::solveWeights(method, c.plan, c.targets, c.support, ff::closeFreeChains(c.plan, c.support),
                                                 Eigen::VectorXd::Zero(c.loads.size()), ff::WeightOptions{});
    const char* name = ff::toString(method);
    EXPECT_FALSE(step.failed()) << name;
    EXPECT_EQ(step.ipopt_status.has_value(), method == ff::CompressionMethod::Ipopt) << name;
    for (int v = 0; v < c.loads.size(); ++v)
      if (c.support[v]) EXPECT_EQ(step.weights[v], 0) << name;
    if (method == ff::CompressionMethod::Flips) EXPECT_TRUE(step.tension_message.empty()) << step.tension_message;
    ff::ShellProblem p;
    p.plan = c.plan;
    p.loads = c.loads;
    p.support = c.support;
    p.support_height = Eigen::VectorXd::Zero(c.loads.size());
    p.method = method;
    const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
    ASSERT_TRUE(r.converged) << name << ": " << r.message;
    EXPECT_TRUE(r.weights == step.weights) << name;  // the same step, bit for bit
    EXPECT_EQ(r.iterations, step.iterations) << name;
  }
}

TEST(WeightStep, NewtonCapIsAFailureValueWordedWithItsFix) {
  const Case c = uniformCase(fftest::delaunayDisk(8));
  ff::WeightOptions o;
  o.capacity.max_iterations = 1;
  const ff::WeightStep step =
      ff::solveWeightsNewton(c.plan, c.targets, c.support, ff::closeFreeChains(c.plan, c.support), Eigen::VectorXd::Zero(c.loads.size()), o);
  ASSERT_TRUE(step.failed());
  EXPECT_EQ(step.failure.kind, ff::SolveFailure::IterationLimit);
  EXPECT_EQ(step.failure.newton_status, ff::NewtonStatus::MaxIterations);
  EXPECT_EQ(step.failure.flip_round, 0);
  EXPECT_EQ(step.failure.ipopt_failure, ff::CompressionIpoptFailure::None);
  EXPECT_GT(step.failure.capacity_error, 0);
  EXPECT_TRUE(step.weights.allFinite());
  const std::string m = ff::describeWeightFailure(step, {c.plan, c.loads, c.support, ff::closeFreeChains(c.plan, c.support), c.H, c.H, o});
  EXPECT_EQ(m.rfind("Newton on C did not converge", 0), 0u) << m;
  EXPECT_NE(m.find("\"max_iterations\" (now 1)"), std::string::npos) << m;
  EXPECT_NE(m.find("; the best iterate is written"), std::string::npos) << m;
}

TEST(WeightStep, FlipsAndIpoptCapsNameTheirSolver) {
  const Case c = uniformCase(fftest::obtuseWithHole());
  ff::WeightOptions o;
  o.capacity.max_iterations = 1;
  o.ipopt.max_iterations = 1;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(c.loads.size());
  const ff::WeightStep flips = ff::solveWeightsFlips(c.plan, c.targets, c.support, ff::closeFreeChains(c.plan, c.support), zero, o);
  ASSERT_TRUE(flips.failed());
  EXPECT_EQ(flips.failure.kind, ff::SolveFailure::IterationLimit);
  EXPECT_EQ(flips.failure.flip_round, 1);
  EXPECT_NE(ff::describeWeightFailure(flips, {c.plan, c.loads, c.support, ff::closeFreeChains(c.plan, c.support), c.H, c.H, o}).find("flip round 1"),
            std::string::npos);
  const ff::WeightStep ipopt = ff::solveWeightsIpopt(c.plan, c.targets, c.support, ff::closeFreeChains(c.plan, c.support), zero, o);
  ASSERT_TRUE(ipopt.failed());
  EXPECT_EQ(ipopt.failure.kind, ff::SolveFailure::IterationLimit);
  EXPECT_EQ(ipopt.failure.ipopt_failure, ff::CompressionIpoptFailure::IpoptFailed);
  EXPECT_EQ(ipopt.ipopt_status, ff::IpoptStatus::MaximumIterationsExceeded);
  const std::string m = ff::describeWeightFailure(ipopt, {c.plan, c.loads, c.support, ff::closeFreeChains(c.plan, c.support), c.H, c.H, o});
  EXPECT_EQ(m.rfind("ipopt: Ipopt failed with status Maximum_Iterations_Exceeded", 0), 0u) << m;
  EXPECT_NE(m.find("; the last iterate is written)"), std::string::npos) << m;
}

TEST(WeightStep, CancelThrows) {
  const Case c = uniformCase(fftest::delaunayDisk(6));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(c.loads.size());
  int calls = 0;
  const ff::SolveCallback stop = [&](const ff::SolveProgress&) { return ++calls < 1; };
  for (auto method : {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    calls = 0;
    EXPECT_THROW(ff::solveWeights(method, c.plan, c.targets, c.support, ff::closeFreeChains(c.plan, c.support), zero, ff::WeightOptions{}, stop), ff::Error)
        << ff::toString(method);
    EXPECT_EQ(calls, 1);
  }
}

}  // namespace

TEST(WeightStep, AnIpoptOptimumWithEmptyCellsAtHAutoSuggestsFlipsNotAnotherH) {
  const Case c = uniformCase(fftest::delaunayDisk(4));
  ff::WeightStep step;
  step.weights = Eigen::VectorXd::Zero(c.loads.size());
  step.ipopt_status = ff::IpoptStatus::SolveSucceeded;
  step.failure.kind = ff::SolveFailure::Ipopt;
  step.failure.ipopt_failure = ff::CompressionIpoptFailure::EmptyCells;
  step.failure.ipopt_message = "Ipopt's optimum (Solve_Succeeded) leaves 3 loaded vertices with an empty dual cell";
  const ff::ChainClosure closure = ff::closeFreeChains(c.plan, c.support);
  const std::string at_auto = ff::describeWeightFailure(step, {c.plan, c.loads, c.support, closure, c.H, c.H, {}});
  EXPECT_NE(at_auto.find("try method \"flips\""), std::string::npos) << at_auto;
  EXPECT_EQ(at_auto.find("nearest"), std::string::npos) << at_auto;  // no "the H nearest to H that worked is H"
  const std::string off_auto = ff::describeWeightFailure(step, {c.plan, c.loads, c.support, closure, 1.2 * c.H, c.H, {}});
  EXPECT_NE(off_auto.find("the H nearest to"), std::string::npos) << off_auto;
}
