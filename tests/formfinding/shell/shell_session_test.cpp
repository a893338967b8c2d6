// ShellSession (issue 16, item 1): warm re-solves after a change of H, rise or loads give the cold
// solve's shell (weights within the solver's tolerance, heights to 1e-10 of the rise) in fewer
// Newton steps and (almost) no factorisation; a rise-only change takes neither; a plan whose connectivity, positions or supports
// changed starts cold and gives exactly the cold solve; every method and free chains.
#include <gtest/gtest.h>

#include "formfinding/base/error.h"
#include "formfinding/shell/shell_session.h"
#include "formfinding/shell/supports.h"
#include "support/arched_plans.h"
#include "support/disk_dome.h"

namespace {

// Warm and cold give the same shell: heights to 1e-10 of the largest height, weights to the capacity
// tolerance's scale (the mean target area x 1e-8), both in equilibrium.
void expectSameShell(const ff::SelfSupportingResult& warm, const ff::SelfSupportingResult& cold) {
  ASSERT_TRUE(warm.converged) << warm.message;
  ASSERT_TRUE(cold.converged) << cold.message;
  const double zmax = cold.heights.cwiseAbs().maxCoeff();
  EXPECT_LE((warm.heights - cold.heights).cwiseAbs().maxCoeff(), 1e-10 * zmax);
  double mean_target = 0;
  int n = 0;
  for (Eigen::Index v = 0; v < cold.targets.size(); ++v)
    if (cold.targets[v] > 0) mean_target += cold.targets[v], ++n;
  mean_target /= n;
  EXPECT_LE((warm.weights - cold.weights).cwiseAbs().maxCoeff(), 1e-8 * mean_target);
  EXPECT_LE(warm.equilibrium_residual, 1e-12);
}

TEST(ShellSession, WarmChangesOfHRiseAndLoadsGiveTheColdShell) {
  ff::ShellProblem p = fftest::diskDome(0.5);
  ff::ShellSession session;
  const ff::SelfSupportingResult first = session.solve(p);
  ASSERT_TRUE(first.converged) << first.message;
  EXPECT_FALSE(session.lastWasWarm());
  const int cold_factorizations = session.lastFactorizations();
  EXPECT_GE(cold_factorizations, 1);
  EXPECT_LE(cold_factorizations, first.iterations + 1);  // at most one per Newton step and one for the lift
  const double H = first.H;

  p.H = 1.1 * H;  // H up by 10%: warm from the last weights
  const ff::SelfSupportingResult warm_h = session.solve(p);
  EXPECT_TRUE(session.lastWasWarm());
  const ff::SelfSupportingResult cold_h = ff::solveSelfSupporting(p);
  expectSameShell(warm_h, cold_h);
  EXPECT_LT(warm_h.iterations, cold_h.iterations);
  EXPECT_LE(session.lastFactorizations(), 1);  // the kept factors precondition CG instead

  p.rise = 2.5;  // only the stress scale changes: no Newton step at all
  const ff::SelfSupportingResult warm_rise = session.solve(p);
  EXPECT_TRUE(session.lastWasWarm());
  EXPECT_EQ(warm_rise.iterations, 0);
  EXPECT_EQ(session.lastFactorizations(), 0);
  EXPECT_NEAR(warm_rise.max_height, 2.5, 1e-12);
  expectSameShell(warm_rise, ff::solveSelfSupporting(p));

  for (Eigen::Index v = 0; v < p.loads.size(); v += 3) p.loads[v] *= 1.5;  // a brush stroke
  const ff::SelfSupportingResult warm_loads = session.solve(p);
  EXPECT_TRUE(session.lastWasWarm());
  const int warm_factorizations = session.lastFactorizations();
  ff::ShellSession cold_session;
  const ff::SelfSupportingResult cold_loads = cold_session.solve(p);
  EXPECT_FALSE(cold_session.lastWasWarm());
  expectSameShell(warm_loads, cold_loads);
  // Every third load up by half is far from the last weights: about as many steps as the cold solve
  // (whose direct Newton takes 4 here) and no more factorisations.
  EXPECT_LE(warm_loads.iterations, cold_loads.iterations + 1);
  EXPECT_LE(warm_factorizations, cold_session.lastFactorizations());
}

TEST(ShellSession, EveryMethodAndFreeChainsWarm) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.8);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    support[ff::nearestVertex(plan, x, y)] = true;
  for (ff::CompressionMethod m : {ff::CompressionMethod::Newton, ff::CompressionMethod::Ipopt, ff::CompressionMethod::Flips}) {
    SCOPED_TRACE(ff::toString(m));
    ff::ShellProblem p = fftest::uniformProblemOn(plan, support);
    p.method = m;
    ff::ShellSession session;
    const ff::SelfSupportingResult first = session.solve(p);
    ASSERT_TRUE(first.converged) << first.message;
    p.H = 1.05 * first.H;
    const ff::SelfSupportingResult warm = session.solve(p);
    EXPECT_TRUE(session.lastWasWarm());
    expectSameShell(warm, ff::solveSelfSupporting(p));
    EXPECT_EQ(warm.free_edges.size(), 4u);
  }
}

TEST(ShellSession, AChangedPlanOrSupportsStartsColdAndIsTheColdSolve) {
  const ff::ShellProblem p = fftest::diskDome(0.6);
  ff::ShellSession session;
  session.solve(p);
  // Another connectivity (a finer mesh of the same outline).
  const ff::ShellProblem finer = fftest::diskDome(0.5);
  const ff::SelfSupportingResult a = session.solve(finer);
  EXPECT_FALSE(session.lastWasWarm());
  const ff::SelfSupportingResult cold = ff::solveSelfSupporting(finer);
  EXPECT_EQ(a.weights, cold.weights);  // bit for bit: nothing of the old plan was used
  EXPECT_EQ(a.heights, cold.heights);
  // The same connectivity, one vertex moved.
  ff::ShellProblem moved = finer;
  for (auto v : moved.plan.vertices())
    if (!moved.plan.is_boundary(v)) {
      auto q = moved.plan.point(v);
      q[0] += 1e-3;
      moved.plan.set_point(v, q);
      break;
    }
  session.solve(moved);
  EXPECT_FALSE(session.lastWasWarm());
  EXPECT_EQ(session.result().heights, ff::solveSelfSupporting(moved).heights);
  // One more support.
  ff::ShellProblem pinned = moved;
  for (auto v : pinned.plan.vertices())
    if (!pinned.plan.is_boundary(v)) {
      pinned.support[v.idx()] = true;
      break;
    }
  session.solve(pinned);
  EXPECT_FALSE(session.lastWasWarm());
  EXPECT_EQ(session.result().heights, ff::solveSelfSupporting(pinned).heights);
}

TEST(ShellSession, AFailedSolveLeavesTheSessionAndBadStartsAreRefused) {
  ff::ShellProblem p = fftest::diskDome(0.6);
  ff::ShellSession session;
  EXPECT_THROW(session.result(), ff::Error);
  const ff::SelfSupportingResult first = session.solve(p);
  ff::ShellProblem bad = p;
  bad.H = 1e-9;  // infeasible: the free cells would need more than the plan area
  EXPECT_THROW(session.solve(bad), ff::Error);
  EXPECT_EQ(session.result().heights, first.heights);
  p.H = 1.02 * first.H;
  session.solve(p);
  EXPECT_TRUE(session.lastWasWarm());
  session.reset();
  session.solve(p);
  EXPECT_FALSE(session.lastWasWarm());

  ff::SelfSupportingOptions o;
  o.start_weights = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(ff::solveSelfSupporting(p, o), ff::Error);
  o.start_weights = Eigen::VectorXd::Constant(p.plan.n_vertices(), std::nan(""));
  EXPECT_THROW(ff::solveSelfSupporting(p, o), ff::Error);
}

}  // namespace
