// The capacity energy over a weight space (space_capacity.h), shared by Newton and Ipopt, and its
// Hessian's assembly (space_laplacian.h). Two kinds of space on two plans each: the supports held
// and every other vertex free (WeightSpace::allBut, the plain solve), and a random space whose
// vertices share columns with several entries (the shape of a free chain's closure space).
// Checked: gradient and Hessian by finite differences, the value C(w) / scale^2 up to a constant,
// the scale only rescaling, the domain, and the assembled Hessian against B^T (1/2 Delta^w) B, bit
// for bit against LaplacianAssembler's reduced matrix on a selection space.
#include "formfinding/weights/space_capacity.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "formfinding/base/free_vertex_index.h"
#include "formfinding/mesh/laplacian.h"
#include "formfinding/weights/capacity_energy.h"
#include "formfinding/weights/space_laplacian.h"
#include "support/fixtures.h"
#include "support/random_weights.h"

namespace {

struct EnergyCase {
  ff::WeightedTriangulation wt;
  std::vector<bool> fixed;
  Eigen::VectorXd targets, w;
  explicit EnergyCase(const ff::TriMesh& mesh) : wt(mesh), fixed(wt.isBoundaryVertex()) {
    w = fftest::randomDualMetricWeights(wt, 7);
    targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs();
    for (int v = 0; v < wt.numVertices(); ++v) targets[v] *= 1 + 0.05 * std::cos(3.0 * v);  // nonzero at fixed ones too
  }
};

// Boundary vertices held at `offset`; every interior vertex gets 1-3 entries in 2 + #V/3 shared
// columns (seeded), so columns mix vertices and rows mix columns, as a free chain's space does.
ff::WeightSpace sharedColumnSpace(const EnergyCase& s, unsigned seed) {
  std::mt19937 rng(seed);
  const int nv = s.wt.numVertices(), nu = 2 + nv / 3;
  std::uniform_int_distribution<int> column(0, nu - 1), count(1, 3);
  std::uniform_real_distribution<double> value(-1.5, 1.5);
  std::vector<Eigen::Triplet<double>> entries;
  for (int v = 0; v < nv; ++v) {
    if (s.fixed[v]) continue;
    entries.emplace_back(v, v % nu, 1.0);  // every column used, every interior row nonzero
    for (int k = count(rng) - 1; k > 0; --k) entries.emplace_back(v, column(rng), value(rng));
  }
  ff::WeightSpace space = ff::WeightSpace::allBut(s.fixed, s.w);
  space.basis.resize(nv, nu);
  space.basis.setFromTriplets(entries.begin(), entries.end());
  return space;
}

std::vector<ff::WeightSpace> spacesOf(const EnergyCase& s) {
  return {ff::WeightSpace::allBut(s.fixed, s.w), sharedColumnSpace(s, 11)};
}

// The coordinates of s.w in the space, / scale (exact for the selection space; the nearest point for
// the shared one, which is as good a place to differentiate as any).
Eigen::VectorXd coordinatesOf(const EnergyCase& s, const ff::WeightSpace& space, double scale) {
  return space.coordinates(s.w) / scale;
}

TEST(SpaceCapacity, GradientAndHessianByFiniteDifferences) {
  for (const ff::TriMesh& mesh : {fftest::obtuseWithHole(), fftest::delaunayDisk(5)})
    for (double scale : {1.0, 0.37}) {
      EnergyCase s(mesh);
      for (const ff::WeightSpace& space : spacesOf(s)) {
        ff::SpaceCapacity f(s.wt, s.targets, space, scale);
        const Eigen::VectorXd x = coordinatesOf(s, space, scale);
        Eigen::VectorXd g;
        f.gradient(x, g);
        Eigen::SparseMatrix<double> H;
        f.hessian(x, H);
        const Eigen::MatrixXd Hd(H);
        const double h = 1e-4 * s.wt.edgeLengths().mean() * s.wt.edgeLengths().mean() / scale;
        double g_err = 0, h_err = 0;
        for (int r = 0; r < space.numUnknowns(); ++r) {
          Eigen::VectorXd xp = x, xm = x;
          xp[r] += h;
          xm[r] -= h;
          g_err = std::max(g_err, std::abs((f.value(xp) - f.value(xm)) / (2 * h) - g[r]));
          Eigen::VectorXd gp, gm;
          f.gradient(xp, gp);
          f.gradient(xm, gm);
          h_err = std::max(h_err, ((gp - gm) / (2 * h) - Hd.col(r)).cwiseAbs().maxCoeff());
        }
        const std::string what = "scale " + std::to_string(scale) + ", " + std::to_string(space.numUnknowns()) + " unknowns";
        EXPECT_LT(g_err, 1e-6 * g.lpNorm<Eigen::Infinity>()) << what;
        EXPECT_LT(h_err, 1e-6 * Hd.cwiseAbs().maxCoeff()) << what;
        EXPECT_LT((Hd - Eigen::MatrixXd(Hd.transpose())).cwiseAbs().maxCoeff(), 1e-15 * Hd.cwiseAbs().maxCoeff()) << what;
      }
    }
}

TEST(SpaceCapacity, IsTheCapacityEnergyOnTheFreeWeights) {
  EnergyCase s(fftest::delaunayDisk(5));
  const ff::FreeVertexIndex index(s.fixed);
  const ff::WeightSpace space = ff::WeightSpace::allBut(s.fixed, s.w);
  ff::SpaceCapacity f(s.wt, s.targets, space);
  const ff::CapacityEnergy C(s.wt, s.targets);
  const Eigen::VectorXd x = coordinatesOf(s, space, 1.0);
  EXPECT_TRUE(f.expand(x) == s.w);
  // The gradient is a* - target on the unknowns, in the order of the free vertices.
  Eigen::VectorXd g;
  f.gradient(x, g);
  const Eigen::VectorXd gc = C.gradient(s.w);
  ASSERT_EQ(g.size(), index.size());
  for (int r = 0; r < index.size(); ++r) EXPECT_EQ(g[r], gc[index.vertex_of[r]]);
  // The value differs from C only by the fixed vertices' constant sum_fixed w_v target_v.
  Eigen::VectorXd x2 = x;
  x2.array() += 0.01 * s.wt.edgeLengths().mean() * s.wt.edgeLengths().mean();
  const Eigen::VectorXd w2 = f.expand(x2);  // a copy: expand() reuses its buffer
  const double shift1 = C.value(s.w) - f.value(x), shift2 = C.value(w2) - f.value(x2);
  double constant = 0;
  for (int v = 0; v < s.wt.numVertices(); ++v)
    if (s.fixed[v]) constant -= s.w[v] * s.targets[v];
  EXPECT_NEAR(shift1, constant, 1e-12 * std::abs(C.value(s.w)) + 1e-300);
  EXPECT_NEAR(shift2, constant, 1e-12 * std::abs(C.value(s.w)) + 1e-300);
}

TEST(SpaceCapacity, ScaleOnlyRescales) {
  EnergyCase s(fftest::obtuseWithHole());
  const double L2 = s.wt.edgeLengths().mean() * s.wt.edgeLengths().mean();
  for (const ff::WeightSpace& space : spacesOf(s)) {
    ff::SpaceCapacity plain(s.wt, s.targets, space), scaled(s.wt, s.targets, space, L2);
    const Eigen::VectorXd x1 = coordinatesOf(s, space, 1.0), xs = x1 / L2;
    EXPECT_NEAR(scaled.value(xs), plain.value(x1) / (L2 * L2), 1e-12 * std::abs(plain.value(x1)) / (L2 * L2));
    Eigen::VectorXd g1, gs;
    plain.gradient(x1, g1);
    scaled.gradient(xs, gs);
    EXPECT_LT((gs - g1 / L2).cwiseAbs().maxCoeff(), 1e-12 * g1.cwiseAbs().maxCoeff() / L2);
    Eigen::SparseMatrix<double> H1, Hs;
    plain.hessian(x1, H1);
    scaled.hessian(xs, Hs);
    EXPECT_LT((Eigen::MatrixXd(Hs) - Eigen::MatrixXd(H1)).cwiseAbs().maxCoeff(),
              1e-12 * Eigen::MatrixXd(H1).cwiseAbs().maxCoeff());
  }
}

TEST(SpaceCapacity, DomainIsFiniteAndOptionallyEq8) {
  EnergyCase s(fftest::delaunayDisk(4));
  const ff::WeightSpace space = ff::WeightSpace::allBut(s.fixed);
  ff::SpaceCapacity loose(s.wt, s.targets, space), strict(s.wt, s.targets, space, 1.0, true);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(space.numUnknowns());
  EXPECT_TRUE(loose.inDomain(x));
  EXPECT_TRUE(strict.inDomain(x));
  x[0] = 1e3 * s.wt.edgeLengths().maxCoeff() * s.wt.edgeLengths().maxCoeff();  // far outside Eq. 8
  EXPECT_TRUE(loose.inDomain(x));
  EXPECT_FALSE(strict.inDomain(x));
  x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(loose.inDomain(x));
}

TEST(SpaceLaplacian, IsBTransposeDeltaBAndKeepsItsPattern) {
  for (const ff::TriMesh& mesh : {fftest::obtuseWithHole(), fftest::delaunayDisk(5)}) {
    EnergyCase s(mesh);
    const Eigen::VectorXd stars = s.wt.dualLengths(s.w).cwiseQuotient(s.wt.edgeLengths());
    const Eigen::MatrixXd delta(s.wt.laplacian(s.w));
    for (const ff::WeightSpace& space : spacesOf(s)) {
      const ff::SpaceLaplacianAssembler assembler(s.wt.edges(), space);
      Eigen::SparseMatrix<double> L;
      assembler.assemble(stars, L, 0.5);
      const Eigen::MatrixXd B(space.basis);
      const Eigen::MatrixXd expected = 0.5 * B.transpose() * delta * B;
      EXPECT_LT((Eigen::MatrixXd(L) - expected).cwiseAbs().maxCoeff(), 1e-14 * expected.cwiseAbs().maxCoeff());
      const double* values = L.valuePtr();
      assembler.assemble(2 * stars, L, 0.5);  // same pattern, same buffer, values doubled
      EXPECT_EQ(values, L.valuePtr());
      EXPECT_LT((Eigen::MatrixXd(L) - 2 * expected).cwiseAbs().maxCoeff(), 1e-14 * expected.cwiseAbs().maxCoeff());
    }
    // Every vertex free: the constants are its null space, and the matrix is symmetric.
    const ff::SpaceLaplacianAssembler all(s.wt.edges(), ff::WeightSpace::allBut(std::vector<bool>(s.wt.numVertices())));
    Eigen::SparseMatrix<double> L;
    all.assemble(stars, L);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(s.wt.numVertices());
    EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-13 * stars.cwiseAbs().maxCoeff());
    EXPECT_EQ((Eigen::MatrixXd(L) - Eigen::MatrixXd(L.transpose())).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(SpaceLaplacian, OnASelectionSpaceEqualsTheReducedLaplacianBitForBit) {
  for (const ff::TriMesh& mesh : {fftest::obtuseWithHole(), fftest::delaunayDisk(5)}) {
    EnergyCase s(mesh);
    const ff::FreeVertexIndex index(s.fixed);
    const Eigen::VectorXd stars = s.wt.dualLengths(s.w).cwiseQuotient(s.wt.edgeLengths());
    Eigen::SparseMatrix<double> reduced, in_space;
    ff::LaplacianAssembler(s.wt.edges(), index.unknown).assemble(stars, reduced, 0.5);
    ff::SpaceLaplacianAssembler(s.wt.edges(), ff::WeightSpace::allBut(s.fixed)).assemble(stars, in_space, 0.5);
    ASSERT_EQ(reduced.nonZeros(), in_space.nonZeros());
    for (int k = 0; k < reduced.nonZeros(); ++k) {
      EXPECT_EQ(reduced.innerIndexPtr()[k], in_space.innerIndexPtr()[k]);
      EXPECT_EQ(reduced.valuePtr()[k], in_space.valuePtr()[k]);
    }
  }
}

}  // namespace
