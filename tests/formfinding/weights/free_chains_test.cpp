// Free chains (formfinding/weights/free_chains.h): which boundary runs are chains, their shapes,
// and the invariants of the closure that hold for EVERY weight vector of its weight space:
// chords inside a ghost polygon have dual length 0, and every free vertex (chain vertices included)
// is in horizontal equilibrium with the plan's own edges, sum_j star_ij (x_i - x_j) = 0.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <random>
#include <set>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/supports.h"
#include "formfinding/weights/free_chains.h"
#include "tests/support/arched_plans.h"

namespace {

// The corners of archedSquare(10, ...), counter-clockwise from (0, 0).
std::array<int, 4> corners(const ff::TriMesh& plan) {
  return {ff::nearestVertex(plan, 0, 0), ff::nearestVertex(plan, 10, 0), ff::nearestVertex(plan, 10, 10),
          ff::nearestVertex(plan, 0, 10)};
}

std::vector<bool> cornerSupports(const ff::TriMesh& plan) {
  std::vector<bool> s(plan.n_vertices(), false);
  for (int v : corners(plan)) s[v] = true;
  return s;
}

std::vector<bool> outerBoundarySupports(const ff::TriMesh& plan, double r) {
  std::vector<bool> s(plan.n_vertices(), false);
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && plan.point(v).norm() > 0.5 * r) s[v.idx()] = true;
  return s;
}

// For weights w = w(u) of the space: the spread of the power distance |x_i - p_c|^2 - w_i over each
// chain's vertices (relative to the chain's squared size), and the largest horizontal residual at a
// free vertex with the closed dual lengths l*_plan + ghost, relative to the largest star * length.
struct ClosureFigures {
  double power_spread = 0, horizontal = 0;
};
ClosureFigures figures(const ff::TriMesh& plan, const ff::ChainClosure& c, const std::vector<bool>& support,
                       const Eigen::VectorXd& u) {
  const ff::WeightedTriangulation wt(plan);
  const Eigen::VectorXd w = c.space.weights(u);
  const Eigen::VectorXd ls = wt.dualLengths(w) + c.ghost(u);
  ClosureFigures f;
  for (size_t k = 0; k < c.chains.size(); ++k) {
    const Eigen::Vector2d p = c.dualPoint(static_cast<int>(k), u);
    double lo = 1e300, hi = -1e300, size = 0;
    for (int v : c.chains[k].vertices) {
      const Eigen::Vector2d x = wt.positions().row(v).head<2>().transpose();
      const double power = (x - p).squaredNorm() - w[v];
      lo = std::min(lo, power);
      hi = std::max(hi, power);
      size = std::max(size, (x - p).squaredNorm());
    }
    f.power_spread = std::max(f.power_spread, (hi - lo) / size);
  }
  Eigen::MatrixX2d force = Eigen::MatrixX2d::Zero(wt.numVertices(), 2);
  double scale = 0;
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const Eigen::RowVector2d d = wt.positions().row(i).head<2>() - wt.positions().row(j).head<2>();
    const double star = ls[e] / wt.edgeLengths()[e];
    force.row(i) += star * d;
    force.row(j) -= star * d;
    scale = std::max(scale, std::abs(star) * d.norm());
  }
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!support[v]) f.horizontal = std::max(f.horizontal, force.row(v).norm() / scale);
  return f;
}

void expectClosedForRandomWeights(const ff::TriMesh& plan, const ff::ChainClosure& c, const std::vector<bool>& support,
                                  double magnitude) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-magnitude, magnitude);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd u(c.space.numUnknowns());
    for (int k = 0; k < u.size(); ++k) u[k] = trial == 0 ? 0.0 : U(rng);
    const Eigen::VectorXd w = c.space.weights(u);
    for (int v = 0; v < w.size(); ++v)
      if (support[v]) ASSERT_EQ(w[v], 0.0) << "support " << v;
    const ClosureFigures f = figures(plan, c, support, u);
    EXPECT_LE(f.power_spread, 1e-13) << "trial " << trial;
    EXPECT_LE(f.horizontal, 1e-13) << "trial " << trial;
  }
}

TEST(FreeChains, ArchedSquareOnItsCornersHasFourChainsThatClose) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.8);
  const std::vector<bool> support = cornerSupports(plan);
  const std::vector<ff::FreeChain> chains = ff::findFreeChains(plan, support);
  ASSERT_EQ(chains.size(), 4u);
  std::set<std::pair<int, int>> ends;
  int free_boundary = 0;
  for (const auto& c : chains) {
    EXPECT_FALSE(c.closed);
    EXPECT_TRUE(support[c.vertices.front()] && support[c.vertices.back()]);
    for (size_t k = 1; k + 1 < c.vertices.size(); ++k) EXPECT_FALSE(support[c.vertices[k]]);
    ends.insert(std::minmax(c.vertices.front(), c.vertices.back()));
    free_boundary += c.freeVertices();
    EXPECT_EQ(ff::chainShape(plan, c), ff::ChainShape::Inward);
  }
  const std::array<int, 4> c = corners(plan);
  std::set<std::pair<int, int>> sides;
  for (int k = 0; k < 4; ++k) sides.insert(std::minmax(c[k], c[(k + 1) % 4]));
  EXPECT_EQ(ends, sides);
  int boundary = 0;
  for (auto v : plan.vertices()) boundary += plan.is_boundary(v);
  EXPECT_EQ(free_boundary, boundary - 4);

  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  int interior_free = 0;
  for (auto v : plan.vertices()) interior_free += !plan.is_boundary(v);
  EXPECT_EQ(closure.space.numUnknowns(), interior_free + 4);  // one parameter per chain
  for (const auto& c : closure.chains) EXPECT_EQ(c.columns, 1);
  int chain_edges = 0;
  for (auto e : plan.edges()) {
    EXPECT_EQ(closure.chain_edge[e.idx()], plan.is_boundary(e)) << "edge " << e.idx();
    chain_edges += closure.chain_edge[e.idx()];
    if (!closure.chain_edge[e.idx()]) EXPECT_EQ(closure.ghost_offset[e.idx()], 0.0);
  }
  EXPECT_EQ(closure.ghost_jacobian.nonZeros(), chain_edges);  // one chain column per chain edge
  expectClosedForRandomWeights(plan, closure, support, 0.5);
}

// consistentWeights: the same weights to round-off, supports untouched, and consecutive chain
// vertices at one power distance from p_c to the round-off of their own weights.
TEST(FreeChains, ConsistentWeightsKeepConsecutiveChainVerticesAtOnePowerDistance) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.5);
  const std::vector<bool> support = cornerSupports(plan);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd u(closure.space.numUnknowns());
  for (Eigen::Index k = 0; k < u.size(); ++k) u[k] = 5 * normal(rng);
  const Eigen::VectorXd w = closure.space.weights(u);
  const Eigen::VectorXd c = closure.consistentWeights(plan, w, u);
  EXPECT_LT((c - w).cwiseAbs().maxCoeff(), 1e-11 * (1 + w.cwiseAbs().maxCoeff()));
  for (int v = 0; v < static_cast<int>(support.size()); ++v)
    if (support[v] || !plan.is_boundary(ff::TriMesh::VertexHandle(v))) {
      EXPECT_EQ(c[v], w[v]) << v;
    }
  double before = 0, after = 0;
  for (size_t k = 0; k < closure.chains.size(); ++k) {
    const ff::FreeChain& chain = closure.chains[k];
    const Eigen::Vector2d p = closure.dualPoint(static_cast<int>(k), u);
    for (size_t i = 1; i < chain.vertices.size(); ++i) {
      const int a = chain.vertices[i - 1], b = chain.vertices[i];
      const Eigen::Vector2d xa(plan.point(ff::TriMesh::VertexHandle(a))[0], plan.point(ff::TriMesh::VertexHandle(a))[1]);
      const Eigen::Vector2d xb(plan.point(ff::TriMesh::VertexHandle(b))[0], plan.point(ff::TriMesh::VertexHandle(b))[1]);
      const double exact = (xb - xa).dot(xb + xa - 2 * p);  // w_b - w_a on the family
      before = std::max(before, std::abs(w[b] - w[a] - exact));
      after = std::max(after, std::abs(c[b] - c[a] - exact));
    }
  }
  EXPECT_LE(after, before);
  EXPECT_LT(after, 1e-13 * (1 + w.cwiseAbs().maxCoeff()));
  std::printf("power mismatch of consecutive chain vertices: %.2e before, %.2e after\n", before, after);
  EXPECT_THROW(closure.consistentWeights(plan, w.head(3), u), ff::Error);
}

TEST(FreeChains, CircularChainsStartAtZeroWeightsWithTheirCentreAsDualPoint) {
  // A disk with an oculus: the hole's vertices lie on one circle, so w = 0 closes it (every vertex
  // has power distance r_hole^2 to the centre) and the space's offset is 0 there.
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1.5, 0.5);
  const std::vector<bool> support = outerBoundarySupports(plan, 5);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  ASSERT_EQ(closure.chains.size(), 1u);
  const ff::FreeChain& hole = closure.chains[0];
  EXPECT_TRUE(hole.closed);
  EXPECT_EQ(hole.columns, 3);
  EXPECT_LE(closure.space.offset.cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector2d p = closure.dualPoint(0, Eigen::VectorXd::Zero(closure.space.numUnknowns()));
  EXPECT_LE(p.norm(), 1e-12);
  expectClosedForRandomWeights(plan, closure, support, 0.2);
}

TEST(FreeChains, AHoleWithOneSupportIsOneChainWithTwoParameters) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1.5, 0.5);
  std::vector<bool> support = outerBoundarySupports(plan, 5);
  int on_hole = -1;
  for (auto v : plan.vertices())
    if (plan.is_boundary(v) && !support[v.idx()]) on_hole = v.idx();
  support[on_hole] = true;
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  ASSERT_EQ(closure.chains.size(), 1u);
  EXPECT_FALSE(closure.chains[0].closed);
  EXPECT_EQ(closure.chains[0].vertices.front(), on_hole);
  EXPECT_EQ(closure.chains[0].vertices.back(), on_hole);
  EXPECT_EQ(closure.chains[0].columns, 2);
  expectClosedForRandomWeights(plan, closure, support, 0.2);
}

TEST(FreeChains, StraightAndOutwardChainsAreRefusedNamingTheirSupports) {
  for (const double sag : {0.0, -0.1}) {
    const ff::TriMesh plan = fftest::archedSquare(10, sag, 1.0);
    const std::vector<bool> support = cornerSupports(plan);
    const std::vector<ff::FreeChain> chains = ff::findFreeChains(plan, support);
    ASSERT_EQ(chains.size(), 4u);
    for (const auto& c : chains)
      EXPECT_EQ(ff::chainShape(plan, c), sag == 0 ? ff::ChainShape::Straight : ff::ChainShape::Outward);
    try {
      ff::closeFreeChains(plan, support);
      FAIL() << "sag " << sag << " was closed";
    } catch (const ff::ChainError& e) {
      const std::string m = e.what();
      EXPECT_EQ(e.shape, sag == 0 ? ff::ChainShape::Straight : ff::ChainShape::Outward);
      EXPECT_EQ(e.chain, 0);
      const std::string first = "the free chain between supports " + std::to_string(chains[0].vertices.front()) +
                                " and " + std::to_string(chains[0].vertices.back());
      EXPECT_NE(m.find(first), std::string::npos) << m;
      EXPECT_NE(m.find(sag == 0 ? "is straight in plan" : "bulges outward"), std::string::npos) << m;
      EXPECT_NE(m.find("curve it inward"), std::string::npos) << m;
    }
  }
}

TEST(FreeChains, APlanSupportedOnItsWholeBoundaryHasNoChains) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.0, 1.0);
  std::vector<bool> support(plan.n_vertices(), false);
  for (auto v : plan.vertices()) support[v.idx()] = plan.is_boundary(v);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  EXPECT_FALSE(closure.hasChains());
  EXPECT_EQ(closure.ghost_jacobian.nonZeros(), 0);
  EXPECT_EQ(closure.ghost_offset.cwiseAbs().maxCoeff(), 0.0);
  const ff::WeightSpace all = ff::WeightSpace::allBut(support);
  EXPECT_EQ(closure.space.numUnknowns(), all.numUnknowns());
  EXPECT_TRUE(closure.space.basis.isApprox(all.basis));
}

}  // namespace

// --- Prototype of the solve on a closed plan (the library's weight step comes later) ----------
#include "formfinding/shell/height_lift.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/weights/capacity_energy.h"
#include "solver/newton.h"

namespace {

class SpaceCapacity : public ff::NewtonProblem {
 public:
  SpaceCapacity(const ff::WeightedTriangulation& wt, const ff::WeightSpace& s, Eigen::VectorXd targets)
      : wt_(wt), s_(s), t_(std::move(targets)) {}
  double value(const Eigen::VectorXd& u) override { return ff::capacityEnergy(wt_, s_.weights(u), t_); }
  void gradient(const Eigen::VectorXd& u, Eigen::VectorXd& g) override {
    g = s_.basis.transpose() * (wt_.dualAreas(s_.weights(u)) - t_);
  }
  void hessian(const Eigen::VectorXd& u, Eigen::SparseMatrix<double>& H) override {
    H = (0.5 * (s_.basis.transpose() * wt_.laplacian(s_.weights(u)) * s_.basis)).eval();
  }
  bool inDomain(const Eigen::VectorXd& u) override {
    const Eigen::VectorXd w = s_.weights(u);
    return w.allFinite() && wt_.satisfiesDualMetric(w);
  }

 private:
  const ff::WeightedTriangulation& wt_;
  const ff::WeightSpace& s_;
  Eigen::VectorXd t_;
};

TEST(FreeChains, PrototypeSolveOfAnArchedSquareOnItsCornersIsInExactEquilibrium) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.4);
  const std::vector<bool> support = cornerSupports(plan);
  const ff::ChainClosure closure = ff::closeFreeChains(plan, support);
  const ff::WeightedTriangulation wt(plan), &plan_wt = wt;
  const int nv = wt.numVertices();
  const Eigen::VectorXd loads = ff::uniformVertexLoads(plan, 1.0);
  // H auto on the closed mesh at the start weights.
  const Eigen::VectorXd a0 = ff::WeightedTriangulation(plan).dualAreas(Eigen::VectorXd::Zero(nv));
  double rho = 0, area = 0;
  for (int v = 0; v < nv; ++v)
    if (!support[v]) rho += loads[v], area += a0[v];
  const double H = rho / area;
  Eigen::VectorXd targets = Eigen::VectorXd::Zero(nv);
  for (int v = 0; v < nv; ++v)
    if (!support[v]) targets[v] = loads[v] / H;
  SpaceCapacity problem(plan_wt, closure.space, targets);  // C of the plan, in the closing space
  ff::NewtonOptions options;
  options.gradient_tolerance = 1e-13 * area / nv;
  options.max_iterations = 100;
  std::vector<double> errors;
  const ff::NewtonResult r = ff::minimizeNewton(problem, Eigen::VectorXd::Zero(closure.space.numUnknowns()), options,
                                                [&](const ff::NewtonIterate& it) {
                                                  errors.push_back(it.gradient_norm);
                                                  return true;
                                                });
  std::string trace;
  for (double e : errors) trace += " " + std::to_string(e);
  EXPECT_TRUE(r.converged()) << r.message << trace;
  const Eigen::VectorXd w = closure.space.weights(r.x);
  const Eigen::VectorXd stars = (wt.dualLengths(w) + closure.ghost(r.x)).cwiseQuotient(wt.edgeLengths());
  int tension = 0;
  for (int e = 0; e < wt.numEdges(); ++e)
    if (stars[e] < 0 && (!support[wt.edges()(e, 0)] || !support[wt.edges()(e, 1)])) ++tension;
  const Eigen::VectorXd z = ff::liftHeights(wt.edges(), stars, loads, support, Eigen::VectorXd::Zero(nv));
  // Equilibrium at every free vertex with the plan's edges only: horizontal and vertical.
  Eigen::MatrixX3d f = Eigen::MatrixX3d::Zero(nv, 3);
  for (int e = 0; e < wt.numEdges(); ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const Eigen::RowVector3d d(wt.positions()(i, 0) - wt.positions()(j, 0), wt.positions()(i, 1) - wt.positions()(j, 1),
                               z[i] - z[j]);
    f.row(i) += stars[e] * d;
    f.row(j) -= stars[e] * d;
  }
  double horizontal = 0, vertical = 0, total_reaction = 0;
  for (int v = 0; v < nv; ++v) {
    if (support[v]) {
      total_reaction += loads[v] - f(v, 2);
      continue;
    }
    horizontal = std::max(horizontal, f.row(v).head<2>().norm());
    vertical = std::max(vertical, std::abs(f(v, 2) - loads[v]));
  }
  const double max_load = loads.maxCoeff();
  {
    const ClosureFigures cf = figures(plan, closure, support, r.x);
    double max_force = 0;
    for (int e = 0; e < wt.numEdges(); ++e) max_force = std::max(max_force, std::abs(stars[e]) * wt.edgeLengths()[e]);
    std::printf("power spread %.2e, horizontal/max star*l %.2e, max star*l / max load %.3g, |w|max %.3g\n",
                cf.power_spread, cf.horizontal, max_force / max_load, w.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(horizontal / max_load, 1e-12);
  EXPECT_LE(vertical / max_load, 1e-12);
  EXPECT_NEAR(total_reaction, loads.sum(), 1e-10 * loads.sum());
  std::printf("prototype: %d vertices, %d unknowns, %d Newton steps, H %.4g, tension edges %d, horizontal %.2e, "
              "vertical %.2e, max z %.4g\n",
              nv, closure.space.numUnknowns(), r.iterations, H, tension, horizontal / max_load, vertical / max_load,
              z.maxCoeff());
}

}  // namespace
