// The fit to a target surface (shell_fit.h, fit_deviation.h): the adjoint gradient against finite
// differences, recovery of a solved shell, hemisphere and paraboloid targets against the best solve
// over H with the same rise, and invariance under scaling the plan and the target.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>

#include "formfinding/base/error.h"
#include "formfinding/shell/fit_deviation.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/self_weight.h"
#include "formfinding/shell/shell_fit.h"
#include "formfinding/shell/supports.h"
#include "support/disk_dome.h"
#include "support/fit_expectations.h"
#include "support/target_heights.h"
#include "support/test_files.h"

namespace {

using fftest::hemisphere;
using fftest::paraboloid;

using ff::FitProblem;
using ff::FitResult;
using fftest::expectExactCompression;

double rmsDeviation(const ff::TriMesh& plan, const Eigen::VectorXd& z, const Eigen::VectorXd& target) {
  const Eigen::VectorXd a = ff::vertexAreaShares(plan);
  const Eigen::VectorXd d = z - target;
  return std::sqrt(a.dot(d.cwiseProduct(d)) / a.sum());
}

// The smallest RMS deviation from `target` of the ipopt solves at H = factor * auto with the
// target's rise, over a range of factors (the best a designer steering H and the rise can do).
double bestSolveRms(const ff::ShellProblem& base, const Eigen::VectorXd& target) {
  double rise = 0;
  for (Eigen::Index v = 0; v < target.size(); ++v) rise = std::max(rise, target[v]);
  const double H_auto = ff::automaticH(base.plan, base.loads, base.support);
  double best = INFINITY;
  for (double factor : {0.5, 0.8, 0.9, 0.95, 1.0, 1.002, 1.005, 1.01, 1.02, 1.05}) {
    ff::ShellProblem p = base;
    p.method = ff::CompressionMethod::Ipopt;
    p.H = factor * H_auto;
    p.rise = rise;
    try {
      const ff::SelfSupportingResult r = ff::solveSelfSupporting(p);
      if (r.converged) best = std::min(best, rmsDeviation(p.plan, r.heights, target));
    } catch (const ff::Error&) {
      // an infeasible H: not a candidate
    }
  }
  return best;
}

TEST(FitDeviation, AdjointGradientMatchesFiniteDifferences) {
  const ff::ShellProblem p = fftest::diskDome(1.5);
  const Eigen::VectorXd target = paraboloid(p.plan, 5, 2.0);
  ff::FitDeviation dev(p.plan, p.support, p.loads, p.support_height, target);
  // Weights with every dual length positive: small, smooth ones around w = 0 (a Delaunay plan).
  Eigen::VectorXd w(dev.numFree());
  for (int r = 0; r < dev.numFree(); ++r) w[r] = 0.01 * std::sin(1.7 * r);
  ASSERT_GT(dev.dualLengths(w).minCoeff(), 0);
  const double t = 0.3;
  dev.evaluate(w, t);
  Eigen::VectorXd gw;
  double gt = 0;
  dev.gradient(gw, gt);
  const double h = 1e-6;
  for (int r : {0, dev.numFree() / 3, dev.numFree() - 1}) {
    Eigen::VectorXd wp = w, wm = w;
    wp[r] += h;
    wm[r] -= h;
    const double fd = (dev.evaluate(wp, t) - dev.evaluate(wm, t)) / (2 * h);
    EXPECT_NEAR(gw[r], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "weight of free vertex " << r;
  }
  const double fdt = (dev.evaluate(w, t + h) - dev.evaluate(w, t - h)) / (2 * h);
  EXPECT_NEAR(gt, fdt, 1e-6 * std::max(1.0, std::abs(fdt)));
  EXPECT_GT(std::abs(gt), 1e-3);  // the check is not vacuous
  EXPECT_GT(gw.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ShellFit, RecoversASolvedShell) {
  ff::ShellProblem p = fftest::diskDome(1.0, ff::CompressionMethod::Ipopt);
  p.loads += ff::uniformVertexLoads(p.plan, 0.5);  // more load than the default
  p.H = 1.01 * ff::automaticH(p.plan, p.loads, p.support);
  p.rise = 2.5;
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  FitProblem fp{p, solved.heights};
  const FitResult r = ff::fitShell(fp);
  expectExactCompression(r);
  EXPECT_TRUE(r.target_self_supporting);
  EXPECT_LE(r.max_deviation, 1e-8 * r.diameter);
  std::printf("recovery: %zu vertices, max deviation %.3e (%.3e of the diameter), residual %.3e, %d+%d iterations\n",
              p.plan.n_vertices(), r.max_deviation, r.max_deviation / r.diameter, r.shell.equilibrium_residual,
              r.first_step.iterations, r.refined.iterations);
}

TEST(ShellFit, RecoversASolvedShellUnderItsSelfWeight) {
  // The self weight follows the fitted surface: fitted again until the heights settle, it is the
  // solve's own self weight once the shell is recovered.
  ff::ShellProblem p = fftest::diskDome(1.0, ff::CompressionMethod::Ipopt);
  p.self_weight = {24.0, 0.1};
  p.rise = 2.0;
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  const FitResult r = ff::fitShell(FitProblem{p, solved.heights});
  expectExactCompression(r);
  EXPECT_GE(r.self_weight_iterations, 2);
  EXPECT_LE(r.max_deviation, 1e-8 * r.diameter);
  EXPECT_LE((r.shell.loads - solved.loads).cwiseAbs().maxCoeff(), 1e-8 * solved.loads.maxCoeff());
  std::printf("self weight recovery: max deviation %.3e of the diameter, %d self-weight iterations\n",
              r.max_deviation / r.diameter, r.self_weight_iterations);
}

TEST(ShellFit, SettlesItsSelfWeightOnATargetThatIsNotSelfSupporting) {
  // The hemisphere cannot be balanced: each fit around the last surface's self weight moves the
  // heights by ~1e-5 at the same RMS, so the fits stop when the RMS settles and the fitted weights are
  // lifted again under the self weight of their own surface until that settles (Anderson-accelerated).
  ff::ShellProblem p = fftest::diskDome(1.0, ff::CompressionMethod::Ipopt);
  p.self_weight = {24.0, 0.1};
  const Eigen::VectorXd target = fftest::hemisphere(p.plan, 5);
  const FitResult r = ff::fitShell(FitProblem{p, target});
  expectExactCompression(r);
  EXPECT_GE(r.self_weight_iterations, 2);
  EXPECT_LT(r.self_weight_iterations, 50);
  // The result's loads are the given ones plus the self weight of its own surface.
  Eigen::MatrixX3d X = ff::vertexMatrix(p.plan);
  X.col(2) = r.shell.heights;
  const Eigen::VectorXd own = p.loads + ff::selfWeightLoads(X, ff::faceMatrix(p.plan), p.self_weight);
  EXPECT_LE((r.shell.loads - own).cwiseAbs().maxCoeff(), 1e-9 * own.maxCoeff());
  EXPECT_GT(r.shell.total_load, 2 * p.loads.sum());  // the self weight is most of the load
  std::printf("self weight on a hemisphere: RMS %.4f after %d fits, load %.1f (given %.1f)\n", r.rms_deviation,
              r.self_weight_iterations, r.shell.total_load, p.loads.sum());
}

struct TargetCase {
  const char* name;
  Eigen::VectorXd (*make)(const ff::TriMesh&);
};

class ShellFitTarget : public testing::TestWithParam<TargetCase> {};

TEST_P(ShellFitTarget, IsExactCompressionAndBeatsEverySolveOverH) {
  const ff::ShellProblem p = fftest::diskDome(0.8);
  const Eigen::VectorXd target = GetParam().make(p.plan);
  const FitResult r = ff::fitShell(FitProblem{p, target});
  expectExactCompression(r);
  EXPECT_FALSE(r.target_self_supporting);
  const double best_solve = bestSolveRms(p, target);
  EXPECT_LT(r.rms_deviation, best_solve);
  std::printf("%s: %zu vertices, first step RMS %.3e max %.3e (%d it, %.3f s, %d tension), refined from %s RMS %.3e "
              "max %.3e (%d it, %.3f s), kept %s; best solve RMS %.3e; residual %.3e, diameter %.3g\n",
              GetParam().name, p.plan.n_vertices(), r.first_step.rms, r.first_step.max_abs, r.first_step.iterations,
              r.first_step.seconds, r.first_step.tension_edges, r.refine_from_zero_weights ? "w = 0" : "step 1",
              r.refined.rms, r.refined.max_abs, r.refined.iterations, r.refined.seconds,
              r.refined_kept ? "refined" : "first", best_solve, r.shell.equilibrium_residual, r.diameter);
}

INSTANTIATE_TEST_SUITE_P(Targets, ShellFitTarget,
                         testing::Values(TargetCase{"hemisphere", [](const ff::TriMesh& m) { return hemisphere(m, 5); }},
                                         TargetCase{"paraboloid", [](const ff::TriMesh& m) { return paraboloid(m, 5, 3); }}),
                         [](const testing::TestParamInfo<TargetCase>& info) { return std::string(info.param.name); });

TEST(ShellFit, IsInvariantUnderScalingPlanAndTarget) {
  const ff::ShellProblem p = fftest::diskDome(1.0);
  const Eigen::VectorXd target = hemisphere(p.plan, 5);
  const FitResult r1 = ff::fitShell(FitProblem{p, target});
  const double k = 7.5;
  ff::ShellProblem q = p;
  for (auto v : q.plan.vertices()) q.plan.set_point(v, q.plan.point(v) * k);
  q.loads = ff::uniformVertexLoads(q.plan, 1.0);
  const FitResult r2 = ff::fitShell(FitProblem{q, k * target});
  expectExactCompression(r1);
  expectExactCompression(r2);
  EXPECT_NEAR(r2.diameter, k * r1.diameter, 1e-12 * r2.diameter);
  // The convex first step is the same problem in scaled coordinates: equal to round-off and the
  // QP's tolerance.
  auto relative = [](const ff::FitDeviationFigures& f, double d) { return std::array<double, 2>{f.rms / d, f.max_abs / d}; };
  const auto f1 = relative(r1.first_step, r1.diameter), f2 = relative(r2.first_step, r2.diameter);
  for (int k2 = 0; k2 < 2; ++k2) EXPECT_NEAR(f2[k2], f1[k2], 1e-6 * f1[k2]);
  EXPECT_EQ(r2.target_self_supporting, r1.target_self_supporting);
  // The refinement (non-convex, limited-memory) follows round-off-different paths and stops at its
  // tolerance or iteration limit: the same fit to 1% in the RMS deviation.
  EXPECT_EQ(r2.refine_from_zero_weights, r1.refine_from_zero_weights);
  EXPECT_NEAR(r2.rms_deviation / r2.diameter, r1.rms_deviation / r1.diameter, 1e-2 * r1.rms_deviation / r1.diameter);
}

// The 48-gon of radius 5 meshed without the lattice seed at 0.8 (331 vertices): two neighbours
// cocircular at w = 0 (l*_e(0) = 1e-16 on one edge with a free endpoint), like the bench disks.
ff::ShellProblem cocircularDisk() { return fftest::diskDome(0.8, ff::CompressionMethod::Newton, false); }

TEST(ShellFit, TakesTheBarrierOnACocircularPlanAndBeatsTheLimitedMemoryPath) {
  const ff::ShellProblem p = cocircularDisk();
  const Eigen::VectorXd target = hemisphere(p.plan, 5);
  ff::FitDeviation dev(p.plan, p.support, p.loads, p.support_height, target);
  int closed = 0;  // the case is what it says: some row is shut at w = 0
  for (Eigen::Index e = 0; e < dev.edges().rows(); ++e)
    if ((!p.support[dev.edges()(e, 0)] || !p.support[dev.edges()(e, 1)]) &&
        dev.dualLengthsAtZero()[e] < 1e-6 * dev.planEdgeLengths().mean())
      ++closed;
  ASSERT_GE(closed, 1);
  const FitResult barrier = ff::fitShell(FitProblem{p, target});
  ASSERT_EQ(barrier.refine_method, ff::FitRefineMethod::GaussNewtonBarrier);
  EXPECT_TRUE(*barrier.refine_converged);
  expectExactCompression(barrier);
  EXPECT_TRUE(barrier.refined_kept);
  ff::FitOptions lm;
  lm.refine_method = ff::FitRefineMethod::IpoptLimitedMemory;
  const FitResult limited = ff::fitShell(FitProblem{p, target}, lm);
  ASSERT_EQ(limited.refine_method, ff::FitRefineMethod::IpoptLimitedMemory);
  EXPECT_LE(barrier.rms_deviation, limited.rms_deviation);
  EXPECT_LT(barrier.refined.iterations, limited.refined.iterations);
  std::printf("cocircular disk: %zu vertices, %d closed rows; barrier RMS %.4e of the diameter (%d steps, %.3f s), "
              "limited memory %.4e (%d it, %.3f s)\n",
              p.plan.n_vertices(), closed, barrier.rms_deviation / barrier.diameter, barrier.refined.iterations,
              barrier.refined.seconds, limited.rms_deviation / limited.diameter, limited.refined.iterations,
              limited.refined.seconds);
}

TEST(ShellFit, ACallbackThatReturnsFalseCancels) {
  const ff::ShellProblem p = fftest::diskDome(1.0);
  const Eigen::VectorXd target = hemisphere(p.plan, 5);
  // Every stage reports; stopped in step 2 at its third iteration, and in step 1 at its first.
  for (ff::FitStage stop : {ff::FitStage::Refinement, ff::FitStage::FirstStep}) {
    int first = 0, refine = 0;
    double last_rms = NAN;
    const FitResult r = ff::fitShell(FitProblem{p, target}, {}, [&](const ff::FitProgress& it) {
      (it.stage == ff::FitStage::FirstStep ? first : refine)++;
      if (it.stage == ff::FitStage::Refinement) last_rms = it.error;
      return !(it.stage == stop && (stop == ff::FitStage::FirstStep || refine == 3));
    });
    EXPECT_TRUE(r.cancelled);
    EXPECT_FALSE(r.converged);
    EXPECT_NE(r.message.find("cancelled"), std::string::npos) << r.message;
    if (stop == ff::FitStage::Refinement) {
      EXPECT_GE(first, 1);
      EXPECT_EQ(refine, 3);
      EXPECT_GT(last_rms, 0);
    } else {
      EXPECT_EQ(first, 1);
      EXPECT_EQ(refine, 0);
    }
  }
  // A callback that always returns true changes nothing.
  const FitResult plain = ff::fitShell(FitProblem{p, target});
  int first_calls = 0, refine_calls = 0;
  const FitResult watched = ff::fitShell(FitProblem{p, target}, {}, [&](const ff::FitProgress& it) {
    return ++(it.stage == ff::FitStage::FirstStep ? first_calls : refine_calls) > 0;
  });
  EXPECT_FALSE(watched.cancelled);
  EXPECT_EQ(first_calls, plain.first_step.iterations + 1);  // the start and every QP iteration
  EXPECT_GT(refine_calls, 0);
  EXPECT_LE(refine_calls, plain.refined.iterations);  // its steps that lower mu only do not report
  EXPECT_EQ(watched.rms_deviation, plain.rms_deviation);
}

TEST(ShellFit, RefusesBadProblems) {
  const ff::ShellProblem p = fftest::diskDome(1.5);
  Eigen::VectorXd target = paraboloid(p.plan, 5, 2);
  fftest::expectError([&] { ff::fitShell(FitProblem{p, target.head(3)}); }, {"3 target heights", "plan vertices"});
  Eigen::VectorXd nan_target = target;
  nan_target[4] = NAN;
  fftest::expectError([&] { ff::fitShell(FitProblem{p, nan_target}); }, {"vertex 4", "not a number"});
  fftest::expectError([&] { ff::fitShell(FitProblem{p, -target}); }, {"does not rise above the lowest support"});
  ff::ShellProblem free_edges = p;
  int first_boundary = -1;
  for (auto v : p.plan.vertices())
    if (p.plan.is_boundary(v) && first_boundary < 0) first_boundary = v.idx();
  free_edges.support[first_boundary] = false;  // a free chain along the convex rim: it bulges outward
  fftest::expectError([&] { ff::fitShell(FitProblem{free_edges, target}); }, {"free chain", "outward"});
}

}  // namespace
