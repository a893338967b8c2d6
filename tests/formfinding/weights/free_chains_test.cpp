// Free chains (formfinding/weights/free_chains.h): which boundary runs are chains, their shapes,
// and the invariants of the closure that hold for EVERY weight vector of its weight space:
// chords inside a ghost polygon have dual length 0, and every free vertex (chain vertices included)
// is in horizontal equilibrium with the plan's own edges, sum_j star_ij (x_i - x_j) = 0.
#include <gtest/gtest.h>

#include <array>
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

// The largest |l*| over chords (ghost edges whose two faces fill the same chain polygon) relative
// to the mean plan edge length, and the largest horizontal residual at a free vertex relative to
// the largest star * length, for weights w.
struct ClosureFigures {
  double chord = 0, horizontal = 0;
  int chords = 0;
};
ClosureFigures figures(const ff::ChainClosure& c, const std::vector<bool>& support, const Eigen::VectorXd& w) {
  const ff::WeightedTriangulation wt(c.mesh);
  const Eigen::VectorXd ls = wt.dualLengths(w);
  const Eigen::VectorXd star = ls.cwiseQuotient(wt.edgeLengths());
  ClosureFigures f;
  const double mean = wt.edgeLengths().head(c.plan_edges).mean();
  for (int e = c.plan_edges; e < wt.numEdges(); ++e) {
    const auto h = c.mesh.halfedge_handle(ff::TriMesh::EdgeHandle(e), 0);
    if (c.mesh.is_boundary(c.mesh.edge_handle(h))) continue;  // the closing chord of an open chain
    ++f.chords;
    f.chord = std::max(f.chord, std::abs(ls[e]) / mean);
  }
  Eigen::MatrixX2d force = Eigen::MatrixX2d::Zero(wt.numVertices(), 2);
  double scale = 0;
  for (int e = 0; e < c.plan_edges; ++e) {
    const int i = wt.edges()(e, 0), j = wt.edges()(e, 1);
    const Eigen::RowVector2d d = wt.positions().row(i).head<2>() - wt.positions().row(j).head<2>();
    force.row(i) += star[e] * d;
    force.row(j) -= star[e] * d;
    scale = std::max(scale, std::abs(star[e]) * d.norm());
  }
  for (int v = 0; v < wt.numVertices(); ++v)
    if (!support[v]) f.horizontal = std::max(f.horizontal, force.row(v).norm() / scale);
  return f;
}

void expectClosedForRandomWeights(const ff::ChainClosure& c, const std::vector<bool>& support, double magnitude) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-magnitude, magnitude);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd u(c.space.numUnknowns());
    for (int k = 0; k < u.size(); ++k) u[k] = trial == 0 ? 0.0 : U(rng);
    const Eigen::VectorXd w = c.space.weights(u);
    for (int v = 0; v < w.size(); ++v)
      if (support[v]) ASSERT_EQ(w[v], 0.0) << "support " << v;
    const ClosureFigures f = figures(c, support, w);
    EXPECT_GT(f.chords, 0);
    EXPECT_LE(f.chord, 1e-11) << "trial " << trial;
    EXPECT_LE(f.horizontal, 1e-11) << "trial " << trial;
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
  EXPECT_EQ(closure.plan_edges, static_cast<int>(plan.n_edges()));
  EXPECT_EQ(closure.plan_faces, static_cast<int>(plan.n_faces()));
  int interior_free = 0;
  for (auto v : plan.vertices()) interior_free += !plan.is_boundary(v);
  EXPECT_EQ(closure.space.numUnknowns(), interior_free + 4);  // one parameter per chain
  for (const auto& c : closure.chains) EXPECT_EQ(c.columns, 1);
  // Every chain vertex is now interior to the closed mesh; only the 4 chords between corners remain.
  int closed_boundary_edges = 0;
  for (auto e : closure.mesh.edges()) closed_boundary_edges += closure.mesh.is_boundary(e);
  EXPECT_EQ(closed_boundary_edges, 4);
  expectClosedForRandomWeights(closure, support, 0.5);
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
  const Eigen::Vector2d p = closure.dualPoint(0, Eigen::VectorXd::Zero(plan.n_vertices()));
  EXPECT_LE(p.norm(), 1e-12);
  expectClosedForRandomWeights(closure, support, 0.2);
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
  expectClosedForRandomWeights(closure, support, 0.2);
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
  EXPECT_EQ(closure.mesh.n_faces(), plan.n_faces());
  const ff::WeightSpace all = ff::WeightSpace::allBut(support);
  EXPECT_EQ(closure.space.numUnknowns(), all.numUnknowns());
  EXPECT_TRUE(closure.space.basis.isApprox(all.basis));
}

}  // namespace
