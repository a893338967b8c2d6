// The capacity energy restricted to the free weights (reduced_capacity.h), shared by Newton and
// Ipopt: its gradient and Hessian by finite differences, its value C(w) / scale^2 up to a constant,
// and the scale only rescaling (gradient / scale at x = w / scale).
#include "formfinding/weights/reduced_capacity.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "formfinding/weights/capacity_energy.h"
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

Eigen::VectorXd unknowns(const Eigen::VectorXd& w, const ff::FreeVertexIndex& index, double scale) {
  Eigen::VectorXd x(index.size());
  for (int r = 0; r < index.size(); ++r) x[r] = w[index.vertex_of[r]] / scale;
  return x;
}

TEST(ReducedCapacity, GradientAndHessianByFiniteDifferences) {
  for (double scale : {1.0, 0.37}) {
    EnergyCase s(fftest::obtuseWithHole());
    const ff::FreeVertexIndex index(s.fixed);
    ff::ReducedCapacity f(s.wt, s.targets, index, s.w, scale);
    const Eigen::VectorXd x = unknowns(s.w, index, scale);
    Eigen::VectorXd g;
    f.gradient(x, g);
    Eigen::SparseMatrix<double> H;
    f.hessian(x, H);
    const Eigen::MatrixXd Hd(H);
    const double h = 1e-4 * s.wt.edgeLengths().mean() * s.wt.edgeLengths().mean() / scale;
    double g_err = 0, h_err = 0;
    for (int r = 0; r < index.size(); ++r) {
      Eigen::VectorXd xp = x, xm = x;
      xp[r] += h;
      xm[r] -= h;
      g_err = std::max(g_err, std::abs((f.value(xp) - f.value(xm)) / (2 * h) - g[r]));
      Eigen::VectorXd gp, gm;
      f.gradient(xp, gp);
      f.gradient(xm, gm);
      h_err = std::max(h_err, ((gp - gm) / (2 * h) - Hd.col(r)).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(g_err, 1e-6 * g.lpNorm<Eigen::Infinity>()) << "scale " << scale;
    EXPECT_LT(h_err, 1e-6 * Hd.cwiseAbs().maxCoeff()) << "scale " << scale;
    EXPECT_LT((Hd - Eigen::MatrixXd(Hd.transpose())).cwiseAbs().maxCoeff(), 1e-15 * Hd.cwiseAbs().maxCoeff());
  }
}

TEST(ReducedCapacity, IsTheCapacityEnergyOnTheFreeWeights) {
  EnergyCase s(fftest::delaunayDisk(5));
  const ff::FreeVertexIndex index(s.fixed);
  ff::ReducedCapacity f(s.wt, s.targets, index, s.w);
  const ff::CapacityEnergy C(s.wt, s.targets);
  const Eigen::VectorXd x = unknowns(s.w, index, 1.0);
  EXPECT_TRUE(f.expand(x) == s.w);
  // The gradient is a* - target on the unknowns.
  Eigen::VectorXd g;
  f.gradient(x, g);
  const Eigen::VectorXd gc = C.gradient(s.w);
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

TEST(ReducedCapacity, ScaleOnlyRescales) {
  EnergyCase s(fftest::obtuseWithHole());
  const ff::FreeVertexIndex index(s.fixed);
  const double L2 = s.wt.edgeLengths().mean() * s.wt.edgeLengths().mean();
  ff::ReducedCapacity plain(s.wt, s.targets, index, s.w), scaled(s.wt, s.targets, index, s.w, L2);
  const Eigen::VectorXd x1 = unknowns(s.w, index, 1.0), xs = unknowns(s.w, index, L2);
  EXPECT_NEAR(scaled.value(xs), plain.value(x1) / (L2 * L2), 1e-12 * std::abs(plain.value(x1)) / (L2 * L2));
  Eigen::VectorXd g1, gs;
  plain.gradient(x1, g1);
  scaled.gradient(xs, gs);
  EXPECT_LT((gs - g1 / L2).cwiseAbs().maxCoeff(), 1e-12 * g1.cwiseAbs().maxCoeff() / L2);
  Eigen::SparseMatrix<double> H1, Hs;
  plain.hessian(x1, H1);
  scaled.hessian(xs, Hs);
  EXPECT_LT((Eigen::MatrixXd(Hs) - Eigen::MatrixXd(H1)).cwiseAbs().maxCoeff(), 1e-12 * Eigen::MatrixXd(H1).cwiseAbs().maxCoeff());
}

TEST(ReducedCapacity, DomainIsFiniteAndOptionallyEq8) {
  EnergyCase s(fftest::delaunayDisk(4));
  const ff::FreeVertexIndex index(s.fixed);
  ff::ReducedCapacity loose(s.wt, s.targets, index, Eigen::VectorXd::Zero(s.wt.numVertices()));
  ff::ReducedCapacity strict(s.wt, s.targets, index, Eigen::VectorXd::Zero(s.wt.numVertices()), 1.0, true);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(index.size());
  EXPECT_TRUE(loose.inDomain(x));
  EXPECT_TRUE(strict.inDomain(x));
  x[0] = 1e3 * s.wt.edgeLengths().maxCoeff() * s.wt.edgeLengths().maxCoeff();  // far outside Eq. 8
  EXPECT_TRUE(loose.inDomain(x));
  EXPECT_FALSE(strict.inDomain(x));
  x[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(loose.inDomain(x));
}

}  // namespace
