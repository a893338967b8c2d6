// The closed force diagram of shells with free edges: every segment orthogonal to its edge with
// the solve's closed dual length, and every free-chain edge's segment ending at its chain's p_c.
#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/mesh/weighted_triangulation.h"
#include "formfinding/shell/force_diagram.h"
#include "formfinding/shell/load_map.h"
#include "formfinding/shell/self_supporting.h"
#include "formfinding/shell/supports.h"
#include "support/arched_plans.h"

namespace {

ff::SelfSupportingResult solved(const ff::TriMesh& plan, const std::vector<bool>& support) {
  return ff::solveSelfSupporting(fftest::uniformProblemOn(plan, support));
}

// The invariants of the closed diagram against the solve's own figures.
void expectClosedDiagram(const ff::TriMesh& plan, const ff::SelfSupportingResult& r, size_t chain_edges) {
  const ff::WeightedTriangulation wt(plan);
  const ff::ForceDiagramSegments d = ff::forceDiagramSegments(wt, r.weights, r.free_edges);
  ASSERT_EQ(d.from.rows(), wt.numEdges());
  ASSERT_EQ(r.dual_lengths.size(), wt.numEdges());
  const double scale = r.dual_lengths.cwiseAbs().maxCoeff();
  size_t on_chains = 0;
  for (int e = 0; e < wt.numEdges(); ++e) {
    const Eigen::Vector2d xi = wt.positions().row(wt.edges()(e, 0)).head<2>().transpose();
    const Eigen::Vector2d xj = wt.positions().row(wt.edges()(e, 1)).head<2>().transpose();
    const Eigen::Vector2d s = (d.to.row(e) - d.from.row(e)).transpose();
    EXPECT_NEAR(s.dot((xj - xi).normalized()), 0.0, 1e-9 * scale) << e;
    EXPECT_NEAR(s.norm(), std::abs(r.dual_lengths[e]), 1e-9 * scale) << e;
    if (d.chain[e] < 0) continue;
    ++on_chains;
    EXPECT_EQ(Eigen::Vector2d(d.to.row(e).transpose()), r.free_edges[d.chain[e]].dual_point) << e;
  }
  EXPECT_EQ(on_chains, chain_edges);
}

TEST(ForceDiagram, TheChainsOfAVaultOnItsCornersCloseAtTheirDualPoints) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.1, 0.6);
  std::vector<bool> support(plan.n_vertices(), false);
  for (const auto& [x, y] : {std::pair{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}})
    support[ff::nearestVertex(plan, x, y)] = true;
  const ff::SelfSupportingResult r = solved(plan, support);
  ASSERT_EQ(r.free_edges.size(), 4u);
  size_t edges = 0;
  for (const auto& f : r.free_edges) edges += f.vertices.size() - 1;
  expectClosedDiagram(plan, r, edges);
}

TEST(ForceDiagram, AnOculusClosesAroundItsOneDualPoint) {
  const ff::TriMesh plan = fftest::diskWithOculus(5, 1, 0.6);
  const ff::SelfSupportingResult r = solved(plan, ff::outerBoundaryVertices(plan));
  ASSERT_EQ(r.free_edges.size(), 1u);
  ASSERT_TRUE(r.free_edges[0].closed);
  expectClosedDiagram(plan, r, r.free_edges[0].vertices.size());
}

TEST(ForceDiagram, WithoutChainsItIsThePlanDual) {
  const ff::TriMesh plan = fftest::archedSquare(4, 0.0, 0.6);
  const ff::SelfSupportingResult r = solved(plan, ff::boundaryVertices(plan));
  ASSERT_TRUE(r.free_edges.empty());
  expectClosedDiagram(plan, r, 0);
  const ff::WeightedTriangulation wt(plan);
  const auto plain = wt.dualSegments(r.weights);
  const auto d = ff::forceDiagramSegments(wt, r.weights, r.free_edges);
  EXPECT_EQ(Eigen::MatrixX2d(plain.to.leftCols<2>()), d.to);
}

TEST(ForceDiagram, RefusesWeightsOfTheWrongSizeAndAChainThatIsNoPath) {
  const ff::TriMesh plan = fftest::archedSquare(4, 0.0, 0.6);
  const ff::WeightedTriangulation wt(plan);
  EXPECT_THROW(ff::forceDiagramSegments(wt, Eigen::VectorXd::Zero(3), {}), ff::Error);
  ff::FreeEdgeFigures bad;
  bad.vertices = {0, 2};  // opposite corners: no edge
  EXPECT_THROW(ff::forceDiagramSegments(wt, Eigen::VectorXd::Zero(wt.numVertices()), {bad}), ff::Error);
}

}  // namespace
