// The fit with free support heights (shell_fit.h, FitProblem::free_support_heights; "fit":
// {"supports": "free_heights"}): the adjoint gradient in the support heights against finite
// differences, recovery of a shell solved on supports at other heights than the project gives,
// exact invariance under adding a linear function to the target (the weighted Laplacian has linear
// precision, so the fitted shell tilts with it), stationarity in the support heights, and both
// refinement methods doing better than fixed supports on a tilted target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "formfinding/shell/fit_deviation.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_fit.h"
#include "support/disk_dome.h"
#include "support/fit_expectations.h"
#include "support/target_heights.h"

namespace {

using ff::FitProblem;
using ff::FitResult;
using fftest::expectExactCompression;

// A linear function over the plan: a x + b y + c.
Eigen::VectorXd linear(const ff::TriMesh& plan, double a, double b, double c) {
  Eigen::VectorXd z(static_cast<Eigen::Index>(plan.n_vertices()));
  for (auto v : plan.vertices()) z[v.idx()] = a * plan.point(v)[0] + b * plan.point(v)[1] + c;
  return z;
}

// The problem with free support heights; the project's support heights are set far off (-100) to
// show they are not used.
FitProblem freeHeights(ff::ShellProblem p, const Eigen::VectorXd& target) {
  p.support_height.setConstant(-100);
  FitProblem fp{p, target};
  fp.free_support_heights = true;
  return fp;
}

TEST(FitDeviation, SupportHeightGradientMatchesFiniteDifferences) {
  const ff::ShellProblem p = fftest::diskDome(1.5);
  const Eigen::VectorXd target = fftest::paraboloid(p.plan, 5, 2.0) + linear(p.plan, 0.1, -0.05, 0.3);
  ff::FitDeviation dev(p.plan, p.support, p.loads, target, target, true);
  Eigen::VectorXd w(dev.numFree());
  for (int r = 0; r < dev.numFree(); ++r) w[r] = 0.01 * std::sin(1.7 * r);
  Eigen::VectorXd zb = dev.supportHeightsAtSupports();
  for (int k = 0; k < dev.numSupports(); ++k) zb[k] += 0.2 * std::cos(0.9 * k);
  const double t = 0.3;
  auto f = [&](const Eigen::VectorXd& heights, double tt) {
    dev.setSupportHeights(heights);
    return dev.evaluate(w, tt);
  };
  f(zb, t);
  Eigen::VectorXd gw, gz;
  double gt = 0;
  dev.gradient(gw, gt, &gz);
  ASSERT_EQ(gz.size(), dev.numSupports());
  const double h = 1e-6;
  for (int k : {0, dev.numSupports() / 2, dev.numSupports() - 1}) {
    Eigen::VectorXd zp = zb, zm = zb;
    zp[k] += h;
    zm[k] -= h;
    const double fd = (f(zp, t) - f(zm, t)) / (2 * h);
    EXPECT_NEAR(gz[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "support " << k;
  }
  EXPECT_GT(gz.cwiseAbs().maxCoeff(), 1e-3);  // not vacuous
  const double fdt = (f(zb, t + h) - f(zb, t - h)) / (2 * h);
  f(zb, t);
  dev.gradient(gw, gt, &gz);
  EXPECT_NEAR(gt, fdt, 1e-6 * std::max(1.0, std::abs(fdt)));
  // With fixed support heights the supports' term is not in f and they cannot be set.
  ff::FitDeviation fixed(p.plan, p.support, p.loads, target, target);
  EXPECT_THROW(fixed.setSupportHeights(zb), ff::Error);
}

TEST(ShellFitFreeSupportHeights, RecoversAShellSolvedOnSupportsAtOtherHeights) {
  ff::ShellProblem p = fftest::diskDome(1.0, ff::CompressionMethod::Ipopt);
  for (auto v : p.plan.vertices())
    if (p.support[v.idx()]) {
      const double x = p.plan.point(v)[0], y = p.plan.point(v)[1];
      p.support_height[v.idx()] = 0.15 * x + 0.3 * (x * x - y * y) / 25;  // a tilt and a saddle
    }
  p.H = 1.01 * ff::automaticH(p.plan, p.loads, p.support);
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  const FitResult r = ff::fitShell(freeHeights(p, solved.heights));
  expectExactCompression(r);
  EXPECT_TRUE(r.target_self_supporting);
  EXPECT_LE(r.max_deviation, 1e-8 * r.diameter);
  EXPECT_LE(r.support_max_deviation, 1e-8 * r.diameter);
  std::printf("free support heights, recovery: max deviation %.3e of the diameter\n", r.max_deviation / r.diameter);
}

TEST(ShellFitFreeSupportHeights, TiltsExactlyWithALinearTermOfTheTarget) {
  const ff::ShellProblem p = fftest::diskDome(0.8);
  const Eigen::VectorXd target = fftest::hemisphere(p.plan, 5);
  const Eigen::VectorXd tilt = linear(p.plan, 0.2, -0.1, 0.5);
  const FitResult plain = ff::fitShell(freeHeights(p, target));
  const FitResult tilted = ff::fitShell(freeHeights(p, target + tilt));
  expectExactCompression(plain);
  expectExactCompression(tilted);
  const Eigen::VectorXd z_plain = plain.deviation + target, z_tilted = tilted.deviation + target + tilt;
  EXPECT_LE((z_tilted - z_plain - tilt).cwiseAbs().maxCoeff(), 1e-6 * plain.diameter);
  EXPECT_NEAR(tilted.rms_deviation, plain.rms_deviation, 1e-6 * plain.rms_deviation);
  // Supports held at the project's height 0 cannot follow the tilt: much farther off.
  const FitResult fixed = ff::fitShell(FitProblem{p, target + tilt});
  expectExactCompression(fixed);
  EXPECT_GT(fixed.rms_deviation, 1.5 * tilted.rms_deviation);
  // And without the tilt, freeing the supports does no worse than holding them at the target's rim.
  const FitResult fixed_plain = ff::fitShell(FitProblem{p, target});
  EXPECT_LE(plain.rms_deviation, fixed_plain.rms_deviation * (1 + 1e-6));
  std::printf("hemisphere, %zu vertices: free support heights RMS %.4e (%d steps, supports moved by up to %.3e), "
              "tilted %.4e, fixed supports %.4e (tilted %.4e)\n",
              p.plan.n_vertices(), plain.rms_deviation, plain.refined.iterations, plain.support_max_deviation,
              tilted.rms_deviation, fixed_plain.rms_deviation, fixed.rms_deviation);
}

TEST(ShellFitFreeSupportHeights, IsStationaryInTheSupportHeights) {
  const ff::ShellProblem p = fftest::diskDome(0.8);
  const Eigen::VectorXd target = fftest::hemisphere(p.plan, 5) + linear(p.plan, 0.1, 0.0, 0.0);
  const FitResult r = ff::fitShell(freeHeights(p, target));
  expectExactCompression(r);
  ASSERT_TRUE(r.refined_kept);
  // No constraint acts on z_B, so at the fit df/dz_b = 0, against the size of its two terms.
  ff::FitDeviation dev(p.plan, p.support, r.shell.loads, r.deviation + target, target, true);
  dev.evaluate(dev.gather(r.shell.weights), 1.0 / r.shell.stress_scale);
  EXPECT_LE((dev.heights() - (r.deviation + target)).cwiseAbs().maxCoeff(), 1e-10 * r.diameter);
  Eigen::VectorXd gw, gz;
  double gt = 0;
  dev.gradient(gw, gt, &gz);
  double scale = 0;
  for (int k = 0; k < dev.numSupports(); ++k) {
    const int b = dev.supportVertices()[k];
    scale = std::max(scale, dev.vertexAreas()[b] * std::abs(r.deviation[b]));
  }
  ASSERT_GT(scale, 0);
  EXPECT_LE(gz.cwiseAbs().maxCoeff(), 1e-4 * scale);
  std::printf("stationarity: max |df/dz_b| %.3e against max a_b |d_b| %.3e\n", gz.cwiseAbs().maxCoeff(), scale);
}

TEST(ShellFitFreeSupportHeights, TheLimitedMemoryPathFitsTheSupportHeightsToo) {
  const ff::ShellProblem p = fftest::diskDome(1.0);
  const Eigen::VectorXd target = fftest::hemisphere(p.plan, 5) + linear(p.plan, 0.15, 0.05, 0.0);
  ff::FitOptions lm;
  lm.refine_method = ff::FitRefineMethod::IpoptLimitedMemory;
  const FitResult free_lm = ff::fitShell(freeHeights(p, target), lm);
  const FitResult free_barrier = ff::fitShell(freeHeights(p, target));
  const FitResult fixed_lm = ff::fitShell(FitProblem{p, target}, lm);
  ASSERT_EQ(free_lm.refine_method, ff::FitRefineMethod::IpoptLimitedMemory);
  expectExactCompression(free_lm);
  expectExactCompression(free_barrier);
  EXPECT_LT(free_lm.rms_deviation, 0.8 * fixed_lm.rms_deviation);
  // Both methods reach the same fit (the problem is not convex: to 1%).
  EXPECT_NEAR(free_barrier.rms_deviation, free_lm.rms_deviation, 0.01 * free_lm.rms_deviation);
  std::printf("hemisphere + tilt: free heights limited memory RMS %.4e (%d it), barrier %.4e (%d steps); fixed %.4e\n",
              free_lm.rms_deviation, free_lm.refined.iterations, free_barrier.rms_deviation,
              free_barrier.refined.iterations, fixed_lm.rms_deviation);
}

}  // namespace
