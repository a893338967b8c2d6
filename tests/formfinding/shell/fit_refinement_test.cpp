// The refinement's reduced problem (fit_refinement.h) on two disk meshes: its gradient against
// central finite differences of the lifted deviation, its equilibrium Jacobian G against the
// lift's own derivative (L_FF dz/dx = -G on the equilibrium manifold), its barrier rows against
// the dual lengths; and the refinement recovering a solved shell from the w = 0 shell.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/plan/plan_mesher.h"
#include "formfinding/shell/fit_deviation.h"
#include "formfinding/shell/fit_refinement.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/shell_fit.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/supports.h"
#include "support/disk_dome.h"
#include "support/target_heights.h"

namespace {

using fftest::paraboloid;

// Smooth weights with every dual length positive (small, around w = 0 on a Delaunay plan).
Eigen::VectorXd smallWeights(int n) {
  Eigen::VectorXd w(n);
  for (int r = 0; r < n; ++r) w[r] = 0.01 * std::sin(1.7 * r);
  return w;
}

Eigen::VectorXd freeHeights(const ff::FitDeviation& dev, const Eigen::VectorXd& z) {
  Eigen::VectorXd zf(dev.numFree());
  for (int r = 0; r < dev.numFree(); ++r) zf[r] = z[dev.freeVertices()[r]];
  return zf;
}

class FitReducedDerivatives : public testing::TestWithParam<double> {};

TEST_P(FitReducedDerivatives, MatchFiniteDifferences) {
  const ff::ShellProblem p = fftest::diskDome(GetParam());
  ff::FitDeviation dev(p.plan, p.support, p.loads, p.support_height, paraboloid(p.plan, 5, 2.0));
  ff::FitReducedProblem P(dev, 2.0, 3.0);
  const Eigen::VectorXd x = P.pack(smallWeights(dev.numFree()), 1.3);
  ASSERT_TRUE(P.evaluate(x));
  const Eigen::VectorXd g = P.deviationGradient();
  const Eigen::SparseMatrix<double> G = P.equilibriumJacobian(), L = P.laplacian();
  const Eigen::VectorXd z = freeHeights(dev, P.heights());
  const int n = P.numVariables();
  const double h = 1e-6;
  const Eigen::MatrixXd Gd(G);
  const double g_scale = Gd.cwiseAbs().maxCoeff();
  for (int c : {0, n / 3, n - 2, n - 1}) {  // weights and the stress scale
    Eigen::VectorXd xp = x, xm = x;
    xp[c] += h;
    xm[c] -= h;
    ASSERT_TRUE(P.evaluate(xp));
    const double fp = P.deviation();
    const Eigen::VectorXd zp = freeHeights(dev, P.heights());
    ASSERT_TRUE(P.evaluate(xm));
    const double fm = P.deviation();
    const Eigen::VectorXd zm = freeHeights(dev, P.heights());
    EXPECT_NEAR(g[c], (fp - fm) / (2 * h), 1e-6 * std::max(1.0, std::abs(g[c]))) << "gradient, variable " << c;
    const Eigen::VectorXd Ldz = L * ((zp - zm) / (2 * h));
    EXPECT_LE((Ldz + Gd.col(c)).cwiseAbs().maxCoeff(), 1e-6 * g_scale) << "equilibrium Jacobian column " << c;
  }
  EXPECT_GT(g.cwiseAbs().maxCoeff(), 1e-6);  // the checks are not vacuous
  EXPECT_GT(g_scale, 1e-6);
  // Barrier rows: s l*_e(w) / (s0 ell) on the edges with a free endpoint, in edge order.
  const Eigen::VectorXd rows = P.barrierRows(x);
  const Eigen::VectorXd lstar = dev.dualLengths(P.weights(x));
  const double s = 1.3, s0 = 2.0, ell = dev.planEdgeLengths().mean();
  int k = 0;
  for (Eigen::Index e = 0; e < dev.edges().rows(); ++e) {
    if (p.support[dev.edges()(e, 0)] && p.support[dev.edges()(e, 1)]) continue;
    EXPECT_NEAR(rows[k], s * lstar[e] / (s0 * ell), 1e-12 * std::max(1.0, std::abs(rows[k]))) << "edge " << e;
    ++k;
  }
  EXPECT_EQ(k, P.numBarrierRows());
}

INSTANTIATE_TEST_SUITE_P(TwoMeshes, FitReducedDerivatives, testing::Values(1.5, 0.9));

TEST(FitRefinement, OpeningWeightsAreZeroOnAnOpenPlanAndOpenACocircularOne) {
  const ff::ShellProblem open = fftest::diskDome(0.8);
  ff::FitDeviation dev_open(open.plan, open.support, open.loads, open.support_height, paraboloid(open.plan, 5, 2.0));
  const std::optional<Eigen::VectorXd> w0 = ff::openingWeights(dev_open);
  ASSERT_TRUE(w0.has_value());
  EXPECT_EQ(w0->cwiseAbs().maxCoeff(), 0.0);
  // The 48-gon meshed without the lattice seed has one free edge with l*_e(0) = 1e-16 (cocircular).
  ff::Outline outline;
  for (int i = 0; i < 48; ++i) outline.outer.emplace_back(5 * std::cos(2 * M_PI * i / 48), 5 * std::sin(2 * M_PI * i / 48));
  ff::PlanMeshOptions mo;
  mo.max_edge = 0.8;
  mo.lattice_seed = false;
  const ff::TriMesh plan = ff::meshPlan(outline, mo).mesh;
  const std::vector<bool> support = ff::boundaryVertices(plan);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(plan.n_vertices());
  ff::FitDeviation dev(plan, support, ff::uniformVertexLoads(plan, 1.0), zero, paraboloid(plan, 5, 2.0));
  const double ell = dev.planEdgeLengths().mean();
  const std::optional<Eigen::VectorXd> w = ff::openingWeights(dev);
  ASSERT_TRUE(w.has_value());
  const Eigen::VectorXd l_open = dev.dualLengths(*w);
  int closed = 0;
  for (Eigen::Index e = 0; e < dev.edges().rows(); ++e) {
    if (support[dev.edges()(e, 0)] && support[dev.edges()(e, 1)]) continue;
    const double l0 = dev.dualLengthsAtZero()[e];
    if (l0 < 1e-6 * ell) {
      ++closed;
      EXPECT_GE(l_open[e], 1e-3 * dev.planEdgeLengths()[e]) << "closed edge " << e;  // opened (1% of l_e, scaled)
    } else {
      EXPECT_GE(l_open[e], 0.5 * l0 - 1e-15 * ell) << "open edge " << e;  // others keep half their length
    }
  }
  EXPECT_GE(closed, 1);
  EXPECT_TRUE(ff::refineFitApplies(dev));
}

TEST(FitRefinement, RecoversASolvedShellFromTheZeroWeights) {
  // A newton shell (every member in compression, none at zero force) as the target: the
  // refinement alone, started from the w = 0 shell, finds it again.
  ff::ShellProblem p = fftest::diskDome(1.0, ff::CompressionMethod::Newton);
  p.rise = 2.0;
  const ff::SelfSupportingResult solved = ff::solveSelfSupporting(p);
  ASSERT_TRUE(solved.converged) << solved.message;
  ff::FitDeviation dev(p.plan, p.support, solved.loads, p.support_height, solved.heights);
  const ff::FitRefinement r = ff::refineFit(dev, Eigen::VectorXd::Zero(dev.numFree()), 1.0, 300, 1e-18);
  dev.evaluate(r.w_free, r.t);
  const double diameter = ff::planDiameter(p.plan);
  const double max_dev = (dev.heights() - solved.heights).cwiseAbs().maxCoeff();
  // The line search compares barrier values, which hold the squared deviation: below a deviation of
  // about sqrt(eps) of the diameter their differences are round-off and the search stops (2.2e-8 here;
  // step 1's exact recovery of a solved shell, shell_fit_test.cpp, is the 1e-8 test).
  EXPECT_LE(max_dev, 1e-7 * diameter);
  std::printf("refinement recovery: %zu vertices, max deviation %.3e of the diameter, %d steps, %d lifts\n",
              p.plan.n_vertices(), max_dev / diameter, r.iterations, r.lifts);
}

}  // namespace
