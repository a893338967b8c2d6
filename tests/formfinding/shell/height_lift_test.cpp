// The height lift (Eq. 25): closed form on a disk, equilibrium residuals, reuse of the
// factorisation, the indefinite (tension) fallback, and its errors.
#include "formfinding/shell/height_lift.h"

#include <gtest/gtest.h>

#include "formfinding/base/compensated_sum.h"
#include "formfinding/base/error.h"
#include "formfinding/mesh/weighted_triangulation.h"
#include "support/fixtures.h"
#include "support/random_weights.h"

namespace {

std::vector<bool> boundaryFlags(const ff::WeightedTriangulation& wt) { return wt.isBoundaryVertex(); }

// (Delta^w z)_i - rho_i at free vertices, max abs.
double residual(const ff::WeightedTriangulation& wt, const Eigen::VectorXd& stars, const Eigen::VectorXd& z,
                const Eigen::VectorXd& rho, const std::vector<bool>& support) {
  Eigen::VectorXd lz = Eigen::VectorXd::Zero(wt.numVertices());
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    lz[i] += stars[e] * (z[i] - z[j]);
    lz[j] += stars[e] * (z[j] - z[i]);
  }
  double r = 0;
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!support[v]) r = std::max(r, std::abs(lz[v] - rho[v]));
  return r;
}

// Closed form: with the cotan star, sum_j star_ij |e_ij|^2 = 4 a*_i and sum_j star_ij e_ij = 0 at
// interior vertices, so z = c (R^2 - |x|^2) solves Delta z = 4 c a* with z = 0 on the unit circle.
TEST(HeightLift, ParaboloidOnDiskIsReproducedExactly) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(10));
  const Eigen::VectorXd w0 = Eigen::VectorXd::Zero(wt.numVertices());
  const Eigen::VectorXd stars = wt.stars(w0), a = wt.dualAreas(w0);
  const double c = 0.7;
  const Eigen::VectorXd rho = 4 * c * a;
  const auto support = boundaryFlags(wt);
  const Eigen::VectorXd z = ff::liftHeights(wt.edges(), stars, rho, support, Eigen::VectorXd::Zero(wt.numVertices()));
  double err = 0;
  for (int v = 0; v < wt.numVertices(); ++v)
    err = std::max(err, std::abs(z[v] - c * (1 - wt.positions().row(v).squaredNorm())));
  EXPECT_LT(err, 1e-10);
}

TEST(HeightLift, SupportHeightsAreKeptAndEquilibriumHoldsWithWeights) {
  for (const auto& [name, mesh] : {std::pair<std::string, ff::TriMesh>{"disk", fftest::delaunayDisk(8)},
                                   {"obtuse", fftest::obtuseWithHole()}}) {
    const ff::WeightedTriangulation wt(mesh);
    const Eigen::VectorXd w = fftest::randomDualMetricWeights(wt, 3, 0.1);
    const Eigen::VectorXd stars = wt.stars(w);
    const auto support = boundaryFlags(wt);
    Eigen::VectorXd h(wt.numVertices()), rho(wt.numVertices());
    for (int v = 0; v < wt.numVertices(); ++v) {
      h[v] = support[v] ? 0.1 * wt.positions()(v, 0) + 0.3 : 1e9;  // free entries are ignored
      rho[v] = 0.01 * (1 + 0.5 * std::sin(3 * wt.positions()(v, 1)));
    }
    ff::HeightLifter lifter(wt.edges(), support);
    lifter.factorize(stars);
    const Eigen::VectorXd z = lifter.solve(rho, h);
    for (int v = 0; v < wt.numVertices(); ++v)
      if (support[v]) EXPECT_EQ(z[v], h[v]) << name;
    EXPECT_LT(residual(wt, stars, z, rho, support), 1e-13) << name;
    // Reuse: new stars, same pattern, only the numeric factorisation.
    const Eigen::VectorXd stars2 = wt.stars(fftest::randomDualMetricWeights(wt, 4, 0.1));
    lifter.factorize(stars2);
    const Eigen::VectorXd z2 = lifter.solve(rho, h);
    EXPECT_LT(residual(wt, stars2, z2, rho, support), 1e-13) << name;
    EXPECT_GT((z2 - z).cwiseAbs().maxCoeff(), 0) << name;
  }
}

TEST(HeightLift, IndefiniteStarsFallBackAndStillSolve) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(6));
  Eigen::VectorXd stars = wt.stars(Eigen::VectorXd::Zero(wt.numVertices()));
  // Make a few interior edges strongly negative (tension members): L_FF is no longer SPD.
  int changed = 0;
  for (int e = 0; e < wt.numEdges() && changed < 4; e += 17)
    if (!wt.isBoundaryEdge()[e]) {
      stars[e] = -3.0;
      ++changed;
    }
  const auto support = boundaryFlags(wt);
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(wt.numVertices(), 0.02);
  ff::HeightLifter lifter(wt.edges(), support);
  lifter.factorize(stars);
  EXPECT_FALSE(lifter.positiveDefinite());
  const Eigen::VectorXd z = lifter.solve(rho, Eigen::VectorXd::Zero(wt.numVertices()));
  EXPECT_LT(residual(wt, stars, z, rho, support), 1e-11);
}

TEST(HeightLift, AKeptFactorPreconditionsTheNextLiftWithoutFactorising) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(10));
  const auto support = boundaryFlags(wt);
  const Eigen::VectorXd h = Eigen::VectorXd::Zero(wt.numVertices());
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(wt.numVertices(), 0.01);
  const Eigen::VectorXd stars = wt.stars(fftest::randomDualMetricWeights(wt, 5, 0.1));
  const Eigen::VectorXd stars2 = wt.stars(fftest::randomDualMetricWeights(wt, 6, 0.1));
  ff::HeightLifter lifter(wt.edges(), support);
  lifter.factorize(stars, /*reuse=*/true);  // nothing kept yet: factorises
  EXPECT_EQ(lifter.factorizations(), 1);
  lifter.solve(rho, h);
  lifter.factorize(stars2, /*reuse=*/true);
  const Eigen::VectorXd z = lifter.solve(rho, h);
  EXPECT_EQ(lifter.factorizations(), 1);  // the first factor preconditioned CG
  EXPECT_GT(lifter.cgIterations(), 0);
  EXPECT_LT(residual(wt, stars2, z, rho, support), 1e-13);
  ff::HeightLifter fresh(wt.edges(), support);
  fresh.factorize(stars2);
  EXPECT_LT((z - fresh.solve(rho, h)).cwiseAbs().maxCoeff(), 1e-12 * z.cwiseAbs().maxCoeff());
  // Tension stars: CG with the kept SPD factor fails, the lift factorises (LDL^T) and still solves.
  Eigen::VectorXd tension = stars2;
  int changed = 0;
  for (int e = 0; e < wt.numEdges() && changed < 4; e += 17)
    if (!wt.isBoundaryEdge()[e]) {
      tension[e] = -3.0;
      ++changed;
    }
  lifter.factorize(tension, /*reuse=*/true);
  const Eigen::VectorXd zt = lifter.solve(rho, h);
  EXPECT_EQ(lifter.factorizations(), 2);
  EXPECT_FALSE(lifter.positiveDefinite());
  EXPECT_LT(residual(wt, tension, zt, rho, support), 1e-11);
}

TEST(HeightLift, NoSupportIsAnError) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(2));
  EXPECT_THROW(ff::HeightLifter(wt.edges(), std::vector<bool>(wt.numVertices(), false)), ff::Error);
}

TEST(HeightLift, FreeComponentWithoutSupportIsSingular) {
  // Zero stars around one interior vertex disconnect it from the supports.
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(3));
  Eigen::VectorXd stars = wt.stars(Eigen::VectorXd::Zero(wt.numVertices()));
  for (int e = 0; e < wt.numEdges(); ++e)
    if (wt.edges()(e, 0) == 0 || wt.edges()(e, 1) == 0) stars[e] = 0;
  ff::HeightLifter lifter(wt.edges(), boundaryFlags(wt));
  EXPECT_THROW(lifter.factorize(stars), ff::Error);
}

// Members carrying ~100x the load (free chains): the plain solve leaves a residual of eps times the
// member forces; the compensated refinement brings every free vertex's residual to the round-off
// of its own height, sum_j |star_ij| ulp(z_i), and refine() on rounded heights does the same.
TEST(HeightLift, HeavyMembersLeaveOnlyTheRoundOffOfTheHeights) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(12));
  Eigen::VectorXd stars = wt.stars(Eigen::VectorXd::Zero(wt.numVertices()));
  for (int e = 0; e < wt.numEdges(); e += 3) stars[e] *= 150;
  const auto support = boundaryFlags(wt);
  const int nv = wt.numVertices();
  const Eigen::VectorXd rho = Eigen::VectorXd::Constant(nv, 1e-3);
  Eigen::VectorXd h = Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (support[v]) h[v] = 0.4 + 0.1 * wt.positions()(v, 0);
  ff::HeightLifter lifter(wt.edges(), support);
  lifter.factorize(stars);
  auto worstOverRoundOff = [&](const Eigen::VectorXd& z, const Eigen::VectorXd& loads) {
    Eigen::VectorXd weight = Eigen::VectorXd::Zero(nv);
    std::vector<ff::CompensatedSum> net(nv);
    for (int e = 0; e < wt.numEdges(); ++e) {
      const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
      net[i].addProductOfDifference(stars[e], z[i], z[j]);
      net[j].addProductOfDifference(stars[e], z[j], z[i]);
      weight[i] += std::abs(stars[e]);
      weight[j] += std::abs(stars[e]);
    }
    double worst = 0;
    for (int v = 0; v < nv; ++v)
      if (!support[v]) {
        net[v].add(-loads[v]);
        worst = std::max(worst, std::abs(net[v].value()) / (weight[v] * (std::nextafter(std::abs(z[v]), 1e300) - std::abs(z[v]))));
      }
    return worst;
  };
  const Eigen::VectorXd z = lifter.solve(rho, h);
  EXPECT_LT(worstOverRoundOff(z, rho), 2.0);
  // Heights combined as the rise does (z / s) and off by ~50 ulps, refined against the loads / s.
  const double t = 1.0 / 3.7;
  const Eigen::VectorXd rho_t = t * rho;
  Eigen::VectorXd zt = t * z;
  const Eigen::VectorXd zt_before = zt;
  for (int v = 0; v < nv; ++v)
    if (!support[v]) zt[v] *= 1 + 1e-14 * std::sin(v);
  EXPECT_GT(worstOverRoundOff(zt, rho_t), 10.0);
  lifter.refine(rho_t, zt);
  std::printf("heavy members: residual / round-off of the heights %.2f after the solve, %.2f after refine\n",
              worstOverRoundOff(z, rho), worstOverRoundOff(zt, rho_t));
  EXPECT_LT(worstOverRoundOff(zt, rho_t), 2.0);
  for (int v = 0; v < nv; ++v)
    if (support[v]) EXPECT_EQ(zt[v], zt_before[v]);
}

}  // namespace
