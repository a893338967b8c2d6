// Compression-only weights by Ipopt: l* >= 0 on every edge with a free endpoint, the optional
// Eq. 8 constraints hold, KKT agrees with Newton when nothing is active, and a generic Ipopt
// problem through the adapter.
#include "formfinding/weights/compression_ipopt.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "bench/bench_support.h"
#include "formfinding/weights/capacity_weights.h"
#include "formfinding/base/error.h"
#include "formfinding/shell/supports.h"
#include "formfinding/weights/free_chains.h"
#include "support/arched_plans.h"
#include "support/fixtures.h"

namespace {

// min (x0 - 1)^2 + (x1 - 2)^2 + x0 x1 s.t. x0 + x1 <= 1, x0 >= 0: solution by hand (KKT):
// on x0 + x1 = 1: f = (x0-1)^2 + (1-x0-2)^2 + x0(1-x0) = x0^2 - 2x0 + 1 + x0^2 + 2x0 + 1 + x0 - x0^2
// = x0^2 + x0 + 2, minimised at x0 = -1/2 < 0, so x0 = 0, x1 = 1 (f = 2).
class Quadratic : public ff::IpoptObjective {
 public:
  double value(const Eigen::VectorXd& x) override {
    return (x[0] - 1) * (x[0] - 1) + (x[1] - 2) * (x[1] - 2) + x[0] * x[1];
  }
  void gradient(const Eigen::VectorXd& x, Eigen::VectorXd& g) override {
    g.resize(2);
    g << 2 * (x[0] - 1) + x[1], 2 * (x[1] - 2) + x[0];
  }
  void hessian(const Eigen::VectorXd&, Eigen::SparseMatrix<double>& H) override {
    H.resize(2, 2);
    std::vector<Eigen::Triplet<double>> t = {{0, 0, 2.0}, {1, 0, 1.0}, {0, 1, 1.0}, {1, 1, 2.0}};
    H.setFromTriplets(t.begin(), t.end());
  }
};

TEST(IpoptProblem, SolvesASmallQpWithLinearConstraintAndBound) {
  Quadratic f;
  ff::LinearConstraints c;
  c.A.resize(1, 2);
  c.A.insert(0, 0) = 1;
  c.A.insert(0, 1) = 1;
  c.lower = Eigen::VectorXd::Constant(1, -std::numeric_limits<double>::infinity());
  c.upper = Eigen::VectorXd::Constant(1, 1.0);
  Eigen::VectorXd lo(2), hi(2);
  lo << 0, -std::numeric_limits<double>::infinity();
  hi << std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity();
  const ff::IpoptResult r = ff::solveWithIpopt(f, c, Eigen::Vector2d(0.3, 0.3), lo, hi);
  ASSERT_TRUE(r.success) << ff::toString(r.status);
  EXPECT_EQ(r.status, ff::IpoptStatus::SolveSucceeded);
  EXPECT_NEAR(r.x[0], 0, 1e-8);
  EXPECT_NEAR(r.x[1], 1, 1e-8);
  EXPECT_NEAR(r.value, 2, 1e-8);
  EXPECT_GT(r.iterations, 0);
}

TEST(IpoptProblem, IterationLimitIsAReportedFailure) {
  Quadratic f;
  ff::LinearConstraints c;
  c.A.resize(0, 2);
  ff::IpoptOptions o;
  o.max_iterations = 0;
  const ff::IpoptResult r = ff::solveWithIpopt(f, c, Eigen::Vector2d(5, 5), {}, {}, o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, ff::IpoptStatus::MaximumIterationsExceeded);
}

TEST(CompressionIpopt, DualLengthsNonNegativeOnNonDelaunayPlan) {
  const ff::WeightedTriangulation wt(fftest::obtuseWithHole());
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const Eigen::VectorXd a0 = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  ASSERT_LT(wt.dualLengths(Eigen::VectorXd::Zero(wt.numVertices())).minCoeff(), -1e-3);
  for (bool eq8 : {false, true}) {
    ff::CompressionIpoptOptions o;
    o.dual_metric = eq8;
    const auto r = ff::solveCompressionIpopt(wt, a0.cwiseAbs(), fixed, {}, {}, o);
    EXPECT_EQ(r.status, ff::IpoptStatus::SolveSucceeded);
    const Eigen::VectorXd ls = wt.dualLengths(r.weights);
    for (int e = 0; e < wt.numEdges(); ++e) {
      const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
      if (!fixed[i] || !fixed[j]) EXPECT_GE(ls[e], -1e-12) << "edge " << e;
      if (eq8) EXPECT_LE(std::abs(r.weights[i] - r.weights[j]), wt.edgeLengths()[e] * wt.edgeLengths()[e] * (1 + 1e-9));
    }
    EXPECT_GE(r.min_dual_length, -1e-12);
    EXPECT_GT(r.active_constraints, 0);  // w = 0 meets these targets, but is not compression-only
    for (int v = 0; v < wt.numVertices(); ++v)
      if (fixed[v]) EXPECT_EQ(r.weights[v], 0);
  }
}

TEST(CompressionIpopt, AgreesWithNewtonWhenConstraintsAreInactive) {
  const ff::WeightedTriangulation wt(fftest::delaunayDisk(6));
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  Eigen::VectorXd t = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  for (int v = 0; v < t.size(); ++v) t[v] *= 1 + 0.1 * std::cos(2 * wt.positions()(v, 0));
  const auto n = ff::solveCapacityWeights(wt, t, fixed);
  ASSERT_TRUE(n.converged);
  ASSERT_GT(wt.dualLengths(n.weights).minCoeff(), 0);
  const auto r = ff::solveCompressionIpopt(wt, t, fixed);
  EXPECT_LT((r.weights - n.weights).cwiseAbs().maxCoeff(), 1e-9 * n.weights.cwiseAbs().maxCoeff());
  EXPECT_LT(r.max_rel_area_error, 1e-8);
  EXPECT_EQ(r.active_constraints, 0);
  EXPECT_EQ(r.failure, ff::CompressionIpoptFailure::None);
}

TEST(CompressionIpopt, FailureIsReportedNotAWrongShell) {
  const ff::WeightedTriangulation wt(fftest::obtuseWithHole());
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  ff::CompressionIpoptOptions o;
  o.ipopt.max_iterations = 1;
  const auto r = ff::solveCompressionIpopt(wt, wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs(),
                                           fixed, {}, {}, o);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, ff::CompressionIpoptFailure::IpoptFailed) << r.message;
  EXPECT_EQ(r.status, ff::IpoptStatus::MaximumIterationsExceeded);
  EXPECT_NE(r.message.find("Maximum_Iterations_Exceeded"), std::string::npos) << r.message;
  ASSERT_EQ(r.weights.size(), wt.numVertices());  // the last iterate, for a result marked not converged
  EXPECT_TRUE(r.weights.allFinite());
}

}  // namespace

namespace {

TEST(CompressionIpopt, WorkingSetGivesTheFullProblemsSolution) {
  const ff::WeightedTriangulation wt(fftest::obtuseWithHole());
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const Eigen::VectorXd t = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs();
  ff::CompressionIpoptOptions full, ws;
  full.working_set = false;
  ws.working_set = true;  // default working_set_star
  const auto a = ff::solveCompressionIpopt(wt, t, fixed, {}, {}, full);
  const auto b = ff::solveCompressionIpopt(wt, t, fixed, {}, {}, ws);
  ASSERT_TRUE(a.success) << a.message;
  ASSERT_TRUE(b.success) << b.message;
  EXPECT_EQ(a.rounds, 1);
  EXPECT_LT(b.working_set, a.working_set);
  EXPECT_LT((a.weights - b.weights).cwiseAbs().maxCoeff(), 1e-7 * a.weights.cwiseAbs().maxCoeff());
  EXPECT_GE(b.min_dual_length, -1e-12);
  // A very small working set leaves C unbounded below on the relaxed problem (Ipopt ran off to
  // |w| ~ 1e15): the failed round is repeated with every constraint, and the answer is the same.
  ff::CompressionIpoptOptions tiny = ws;
  tiny.working_set_star = 0.05;
  const auto c = ff::solveCompressionIpopt(wt, t, fixed, {}, {}, tiny);
  ASSERT_TRUE(c.success) << c.message;
  EXPECT_LT((a.weights - c.weights).cwiseAbs().maxCoeff(), 1e-7 * a.weights.cwiseAbs().maxCoeff());
  EXPECT_GE(c.min_dual_length, -1e-12);
  std::printf("working set: default %d of %d constraints in %d round(s); star 0.05: %d in %d round(s)\n",
              b.working_set, a.working_set, b.rounds, c.working_set, c.rounds);
}

TEST(CompressionIpopt, ARelaxedRoundThatRunsAwayIsStoppedAtOnce) {
  // Delaunay of random points, uniform load, H auto, from plain Newton's weights: the relaxed
  // working-set round ran off (C from -4e2 to -1e44) for about 1000 iterations before the round
  // with every constraint solved it in 15 (issue 16). It must be cut off within tens.
  const ff::WeightedTriangulation wt(ffbench::randomPointDisk(2000, 1));
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const int nv = wt.numVertices();
  Eigen::VectorXd rho = Eigen::VectorXd::Zero(nv);
  for (int f = 0; f < wt.numFaces(); ++f)
    for (int c = 0; c < 3; ++c) rho[wt.faces()(f, c)] += wt.faceAreas()[f] / 3;
  const Eigen::VectorXd a0 = wt.dualAreas(Eigen::VectorXd::Zero(nv));
  double sr = 0, sa = 0;
  for (int v = 0; v < nv; ++v)
    if (!fixed[v]) sr += rho[v], sa += a0[v];
  Eigen::VectorXd t = Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (!fixed[v]) t[v] = rho[v] * sa / sr;
  ff::CapacityOptions outside;
  outside.enforce_dual_metric = false;
  const auto newton = ff::solveCapacityWeights(wt, t, fixed, {}, outside);
  ASSERT_TRUE(newton.converged) << newton.message;
  ff::CompressionIpoptOptions full, ws;
  full.working_set = false;
  const auto a = ff::solveCompressionIpopt(wt, t, fixed, {}, newton.weights, full);
  const auto b = ff::solveCompressionIpopt(wt, t, fixed, {}, newton.weights, ws);
  ASSERT_TRUE(a.success) << a.message;
  ASSERT_TRUE(b.success) << b.message;
  EXPECT_GE(b.rounds, 2);  // the relaxed round ran away here
  EXPECT_LE(b.iterations, a.iterations + 60);
  EXPECT_LT((a.weights - b.weights).cwiseAbs().maxCoeff(), 1e-7 * a.weights.cwiseAbs().maxCoeff());
  EXPECT_GE(b.min_dual_length, -1e-12);
  std::printf("random-point plan: all constraints %d iterations; working set %d iterations in %d rounds\n",
              a.iterations, b.iterations, b.rounds);
}

}  // namespace

namespace {

// The corners of archedSquare(10, ...) as supports.
std::vector<bool> squareCorners(const ff::TriMesh& plan) {
  std::vector<bool> s(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    s[ff::nearestVertex(plan, x, y)] = true;
  return s;
}

TEST(CompressionIpopt, ClosedDualLengthJacobianMatchesFiniteDifferences) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 1.0);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, squareCorners(plan));
  const ff::WeightedTriangulation wt(plan);
  const ff::ExtraDualLengths ghost{closure.ghost_offset, closure.ghost_jacobian};
  const Eigen::SparseMatrix<double> D = ff::closedDualLengthJacobian(wt, closure.space, ghost);
  ASSERT_EQ(D.rows(), wt.numEdges());
  ASSERT_EQ(D.cols(), closure.space.numUnknowns());
  auto closed = [&](const Eigen::VectorXd& u) -> Eigen::VectorXd { return wt.dualLengths(closure.space.weights(u)) + closure.ghost(u); };
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  Eigen::VectorXd u(closure.space.numUnknowns());
  for (Eigen::Index k = 0; k < u.size(); ++k) u[k] = normal(rng);
  const Eigen::VectorXd l = closed(u);
  const Eigen::MatrixXd Dd(D);
  double worst = 0;
  const double h = 1e-3;
  for (Eigen::Index k = 0; k < u.size(); ++k) {
    Eigen::VectorXd up = u, um = u;
    up[k] += h;
    um[k] -= h;
    const Eigen::VectorXd fd = (closed(up) - closed(um)) / (2 * h);
    worst = std::max(worst, (fd - Dd.col(k)).cwiseAbs().maxCoeff() / (1 + Dd.col(k).cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-8) << "l* is affine in u: central differences agree to round-off";
  // Affine: l(u) = l(0) + D u.
  const Eigen::VectorXd l0 = closed(Eigen::VectorXd::Zero(u.size()));
  EXPECT_LT((l0 + D * u - l).cwiseAbs().maxCoeff(), 1e-10 * (1 + l.cwiseAbs().maxCoeff()));
}

TEST(CompressionIpopt, InAChainClosureEveryClosedDualLengthIsNonNegative) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.8);
  const std::vector<bool> support = squareCorners(plan);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  const ff::WeightedTriangulation wt(plan);
  Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs();
  for (int v = 0; v < wt.numVertices(); ++v)
    if (support[v]) targets[v] = 0;
  const ff::ExtraDualLengths ghost{closure.ghost_offset, closure.ghost_jacobian};
  const Eigen::VectorXd u0 = Eigen::VectorXd::Zero(closure.space.numUnknowns());
  const auto r = ff::solveCompressionIpoptInSpace(wt, targets, closure.space, ghost, u0);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.coordinates.size(), closure.space.numUnknowns());
  EXPECT_LT((closure.space.weights(r.coordinates) - r.weights).cwiseAbs().maxCoeff(), 1e-9);
  const Eigen::VectorXd l = wt.dualLengths(r.weights) + closure.ghost(r.coordinates);
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!support[wt.edges()(e, 0)] || !support[wt.edges()(e, 1)]) {
      EXPECT_GE(l[e], -1e-12) << e;
    }
  EXPECT_NEAR(r.min_dual_length, [&] {
    double m = 1e300;
    for (int e = 0; e < wt.numEdges(); ++e)
      if (!support[wt.edges()(e, 0)] || !support[wt.edges()(e, 1)]) m = std::min(m, l[e]);
    return m;
  }(), 1e-12);
  // A wrong-sized extra term is refused.
  const ff::ExtraDualLengths bad{Eigen::VectorXd::Zero(3), closure.ghost_jacobian};
  EXPECT_THROW(ff::solveCompressionIpoptInSpace(wt, targets, closure.space, bad, u0), ff::Error);
}

TEST(CompressionIpopt, AFailureWithFreeChainsIsExplainedByTheLpOverTheClosure) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.8);
  const std::vector<bool> support = squareCorners(plan);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  const ff::WeightedTriangulation wt(plan);
  const ff::ExtraDualLengths ghost{closure.ghost_offset, closure.ghost_jacobian};
  // The LP over the closure: an inward-arched vault admits closed dual lengths all positive.
  const ff::CompressionFeasibility lp = ff::compressionFeasibilityInSpace(wt, closure.space, ghost);
  ASSERT_TRUE(lp.solved);
  EXPECT_GT(lp.t_max, 0);
  ASSERT_EQ(lp.weights.size(), wt.numVertices());
  const Eigen::VectorXd u = closure.space.coordinates(lp.weights);
  const Eigen::VectorXd l = wt.dualLengths(lp.weights) + closure.ghost(u);
  for (int e = 0; e < wt.numEdges(); ++e)
    if (!support[wt.edges()(e, 0)] || !support[wt.edges()(e, 1)]) {
      EXPECT_GE(l[e], (lp.t_max - 1e-9) * wt.edgeLengths()[e]) << e;
    }
  // An Ipopt stopped by its limit says that compression weights exist (it used to skip the LP).
  Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices())).cwiseAbs();
  for (int v = 0; v < wt.numVertices(); ++v)
    if (support[v]) targets[v] = 0;
  ff::CompressionIpoptOptions capped;
  capped.ipopt.max_iterations = 1;
  const auto r = ff::solveCompressionIpoptInSpace(wt, targets, closure.space, ghost,
                                                  Eigen::VectorXd::Zero(closure.space.numUnknowns()), capped);
  ASSERT_FALSE(r.success);
  EXPECT_EQ(r.failure, ff::CompressionIpoptFailure::IpoptFailed);
  EXPECT_NEAR(r.feasibility, lp.t_max, 1e-6);
  EXPECT_NE(r.message.find("although weights with every dual length"), std::string::npos) << r.message;
  // The plain entry point is the same LP on WeightSpace::allBut.
  const ff::CompressionFeasibility plain = ff::compressionFeasibility(wt, wt.isBoundaryVertex());
  const ff::CompressionFeasibility space = ff::compressionFeasibilityInSpace(
      wt, ff::WeightSpace::allBut(wt.isBoundaryVertex(), Eigen::VectorXd::Zero(wt.numVertices())), {});
  EXPECT_EQ(plain.t_max, space.t_max);
  EXPECT_EQ(plain.weights, space.weights);
}

}  // namespace
