// The height lift (Eq. 25): closed form on a disk, equilibrium residuals, reuse of the
// factorisation, the indefinite (tension) fallback, and its errors.
#include "formfinding/shell/height_lift.h"

#include <gtest/gtest.h>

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

}  // namespace
