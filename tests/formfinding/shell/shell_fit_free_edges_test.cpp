// The fit on plans with free edges (shell_fit.h; free_chains.h): a vault on its four corners whose
// sides arch inward. The unknowns are the chains' weight-space coordinates counted from a
// compression-only solve (fit_deviation.h): their adjoint gradient against finite differences, a
// shell solved on the plan recovered from its heights, a dome target fitted in exact equilibrium
// (vertical and horizontal, the chains' vertices included) with every member, the chains' own, in
// compression, and a chain that cannot be closed refused with the solve's message.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "formfinding/shell/fit_deviation.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/shell/shell_fit.h"
#include "formfinding/shell/supports.h"
#include "formfinding/weights/free_chains.h"
#include "support/arched_plans.h"
#include "support/fit_expectations.h"
#include "support/test_files.h"

namespace {

using ff::FitProblem;
using ff::FitResult;

// The 10 m square on its four corners, sides arched inward by a tenth of the span.
ff::ShellProblem cornerVault(double max_edge = 0.8, double sag = 0.1) {
  const ff::TriMesh plan = fftest::archedSquare(10, sag, max_edge);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    support[ff::nearestVertex(plan, x, y)] = true;
  return fftest::uniformProblemOn(plan, support);
}

// rise (1 - |x - centre|^2 / 50): 0 at the corners, `rise` at the centre.
Eigen::VectorXd domeTarget(const ff::TriMesh& plan, double rise) {
  Eigen::VectorXd z(static_cast<Eigen::Index>(plan.n_vertices()));
  for (auto v : plan.vertices()) {
    const double dx = plan.point(v)[0] - 5, dy = plan.point(v)[1] - 5;
    z[v.idx()] = rise * (1 - (dx * dx + dy * dy) / 50);
  }
  return z;
}

ff::SelfSupportingResult solved(ff::ShellProblem p, ff::CompressionMethod method, double H_factor) {
  p.method = method;
  p.H = H_factor * ff::automaticH(p.plan, p.loads, p.support);
  p.rise.reset();
  return ff::solveSelfSupporting(p);
}

TEST(FitDeviationFreeEdges, GradientInTheChainSpaceMatchesFiniteDifferences) {
  const ff::ShellProblem p = cornerVault(1.0);
  const ff::ChainClosure closure = ff::closeFreeChains(p.plan, p.support);
  ASSERT_EQ(closure.chains.size(), 4u);
  const ff::SelfSupportingResult start = solved(p, ff::CompressionMethod::Ipopt, 1.0);
  ASSERT_TRUE(start.converged) << start.message;
  const Eigen::VectorXd target = domeTarget(p.plan, 3);
  ff::FitDeviation dev(p.plan, p.support, p.loads, p.support_height, target, false, &closure, start.weights);
  EXPECT_EQ(dev.numWeights(), closure.space.numUnknowns());
  EXPECT_EQ(dev.numFree(), static_cast<int>(p.plan.n_vertices()) - 4);  // heights: the chains' vertices too
  EXPECT_LT(dev.numWeights(), dev.numFree());
  // u = 0 is the reference: the same closed dual lengths as the solve's.
  EXPECT_LT((dev.dualLengths(Eigen::VectorXd::Zero(dev.numWeights())) - start.dual_lengths).cwiseAbs().maxCoeff(),
            1e-12 * start.dual_lengths.cwiseAbs().maxCoeff());
  Eigen::VectorXd u(dev.numWeights());
  for (int k = 0; k < dev.numWeights(); ++k) u[k] = 1e-3 * std::sin(1.3 * k);
  const double t = 1.0 / start.stress_scale;
  dev.evaluate(u, t);
  Eigen::VectorXd gu;
  double gt = 0;
  dev.gradient(gu, gt);
  const double h = 1e-6;
  const int nw = dev.numWeights();
  for (int k : {0, nw / 2, nw - 4, nw - 1}) {  // the last columns are the chains' (free_chains.h)
    Eigen::VectorXd up = u, um = u;
    up[k] += h;
    um[k] -= h;
    const double fd = (dev.evaluate(up, t) - dev.evaluate(um, t)) / (2 * h);
    EXPECT_NEAR(gu[k], fd, 1e-6 * (std::abs(fd) + gu.cwiseAbs().maxCoeff())) << "column " << k;
  }
  const double fd_t = (dev.evaluate(u, t * (1 + 1e-7)) - dev.evaluate(u, t * (1 - 1e-7))) / (2e-7 * t);
  EXPECT_NEAR(gt, fd_t, 1e-6 * std::abs(fd_t));
}

TEST(ShellFitFreeEdges, RecoversAVaultSolvedOnThePlan) {
  const ff::ShellProblem p = cornerVault();
  // Newton leaves tension edges on this plan at every H; ipopt's shell is compression-only with its
  // active members at l* ~ 1e-13 (on the barrier's boundary).
  const ff::SelfSupportingResult target = solved(p, ff::CompressionMethod::Ipopt, 1.15);
  ASSERT_TRUE(target.converged) << target.message;
  ASSERT_EQ(target.tension_edges, 0);
  const FitResult r = ff::fitShell(FitProblem{p, target.heights});
  fftest::expectExactCompression(r);
  EXPECT_LE(r.max_deviation, 1e-8 * r.diameter) << r.message;
  // The target's own weights in the chains' space (no QP, no refinement).
  EXPECT_FALSE(r.refine_from_zero_weights);
  EXPECT_FALSE(r.refined_kept);
  EXPECT_EQ(r.first_step.iterations + r.refined.iterations, 0);
  EXPECT_TRUE(r.target_self_supporting);
  EXPECT_LE(r.target_residual, 1e-10);
  EXPECT_EQ(r.shell.free_edges.size(), 4u);
  // The same member forces (the weights and s are not unique: s l*(u) is what the heights fix).
  EXPECT_LT((r.shell.force_densities - target.force_densities).cwiseAbs().maxCoeff(),
            1e-8 * target.force_densities.cwiseAbs().maxCoeff());
  // Moved off by a bump the loads cannot carry, the target is no longer self-supporting: the
  // refinement starts from the plan's solve and ends near it.
  Eigen::VectorXd bumped = target.heights;
  for (auto v : p.plan.vertices()) {
    const double dx = p.plan.point(v)[0] - 5, dy = p.plan.point(v)[1] - 5;
    bumped[v.idx()] += 1e-3 * std::exp(-(dx * dx + dy * dy));
  }
  const FitResult b = ff::fitShell(FitProblem{p, bumped});
  fftest::expectExactCompression(b);
  EXPECT_TRUE(b.refine_from_zero_weights);  // the start is the solve of the plan (H auto)
  EXPECT_FALSE(b.target_self_supporting);
  EXPECT_LT(b.max_deviation, 1e-3);
  EXPECT_LT(b.max_deviation, 1e-2 * b.first_step.max_abs);
  std::printf("%zu vertices recovered: %.2e of the diameter; bumped by 1e-3: max deviation %.2e (start %.2e) in %d steps\n",
              p.plan.n_vertices(), r.max_deviation / r.diameter, b.max_deviation, b.first_step.max_abs, b.refined.iterations);
}

TEST(ShellFitFreeEdges, FitsADomeInExactCompressionWithClosedChains) {
  const ff::ShellProblem p = cornerVault();
  const Eigen::VectorXd target = domeTarget(p.plan, 3);
  const FitResult r = ff::fitShell(FitProblem{p, target});
  fftest::expectExactCompression(r);
  EXPECT_LE(r.shell.horizontal_residual, 1e-12);  // the chains' cells stay closed
  ASSERT_EQ(r.shell.free_edges.size(), 4u);
  EXPECT_TRUE(r.refined_kept);
  EXPECT_LT(r.rms_deviation, 0.7 * r.first_step.rms) << r.message;  // better than the solve it starts from
  EXPECT_FALSE(r.target_self_supporting);
  EXPECT_GT(r.target_residual, 1e-3);
  // Every free vertex of the chains is fitted too: none keeps the target's height by construction.
  const ff::ChainClosure closure = ff::closeFreeChains(p.plan, p.support);
  double chain_dev = 0;
  for (const ff::FreeChain& c : closure.chains)
    for (int v : c.vertices)
      if (!p.support[v]) chain_dev = std::max(chain_dev, std::abs(r.deviation[v]));
  EXPECT_GT(chain_dev, 0);
  EXPECT_LE(chain_dev, r.max_deviation);
  std::printf("dome on corners, %zu vertices: RMS %.4f (start %.4f), max %.4f, %d steps, residual %.1e, horizontal %.1e\n",
              p.plan.n_vertices(), r.rms_deviation, r.first_step.rms, r.max_deviation, r.refined.iterations, r.shell.equilibrium_residual,
              r.shell.horizontal_residual);
}

TEST(ShellFitFreeEdges, FitsADomeWithAnOculus) {
  // A closed chain (the oculus ring, 3 columns of the space) and a supported rim.
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.6);
  std::vector<bool> support(plan.n_vertices(), false);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 3) support[v.idx()] = true;
  const ff::ShellProblem p = fftest::uniformProblemOn(plan, support);
  Eigen::VectorXd target(static_cast<Eigen::Index>(plan.n_vertices()));
  for (auto v : plan.vertices()) target[v.idx()] = 0.6 * (25 - plan.point(v).sqrnorm()) / 5;  // 2.88 at the ring
  const FitResult r = ff::fitShell(FitProblem{p, target});
  fftest::expectExactCompression(r);
  EXPECT_LE(r.shell.horizontal_residual, 1e-12);
  ASSERT_EQ(r.shell.free_edges.size(), 1u);
  EXPECT_TRUE(r.shell.free_edges[0].closed);
  EXPECT_LE(r.rms_deviation, r.first_step.rms);
  std::printf("oculus, %zu vertices: RMS %.4f (start %.4f), max %.4f, %d steps\n", plan.n_vertices(), r.rms_deviation,
              r.first_step.rms,
              r.max_deviation, r.refined.iterations);
}

TEST(ShellFitFreeEdges, SettlesItsSelfWeight) {
  ff::ShellProblem p = cornerVault(1.0);
  p.self_weight = {24.0, 0.1};
  const FitResult r = ff::fitShell(FitProblem{p, domeTarget(p.plan, 3)});
  fftest::expectExactCompression(r);
  EXPECT_LE(r.shell.horizontal_residual, 1e-12);
  Eigen::MatrixX3d X = ff::vertexMatrix(p.plan);
  X.col(2) = r.shell.heights;
  const Eigen::VectorXd own = p.loads + ff::selfWeightLoads(X, ff::faceMatrix(p.plan), p.self_weight);
  EXPECT_LE((r.shell.loads - own).cwiseAbs().maxCoeff(), 1e-9 * own.maxCoeff());
  std::printf("vault under its self weight: RMS %.4f after %d fits\n", r.rms_deviation, r.self_weight_iterations);
}

TEST(ShellFitFreeEdges, IsInvariantUnderScalingThePlanAndTheTarget) {
  const ff::ShellProblem p = cornerVault(1.0);
  const Eigen::VectorXd target = domeTarget(p.plan, 3);
  const FitResult r = ff::fitShell(FitProblem{p, target});
  ff::ShellProblem q = p;
  const double k = 3.0;
  for (auto v : q.plan.vertices()) q.plan.set_point(v, q.plan.point(v) * k);
  q.loads *= k * k;  // the same load per area
  const FitResult rq = ff::fitShell(FitProblem{q, k * target});
  fftest::expectExactCompression(rq);
  EXPECT_NEAR(rq.rms_deviation / rq.diameter, r.rms_deviation / r.diameter, 1e-6 * r.rms_deviation / r.diameter);
}

TEST(ShellFitFreeEdges, RefusesAChainThatCannotBeClosed) {
  const ff::ShellProblem straight = cornerVault(1.0, 0.0);
  fftest::expectError([&] { ff::fitShell(FitProblem{straight, domeTarget(straight.plan, 3)}); }, {"straight"});
}

}  // namespace
