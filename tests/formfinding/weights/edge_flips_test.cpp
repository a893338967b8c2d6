// Edge flips (Liu et al. 2013 style, §6.1): the result is compression-only, meets the targets, and
// on a convex plan supported on its boundary equals CGAL's regular triangulation of the weighted
// vertices.
#include "formfinding/weights/edge_flips.h"

#include <gtest/gtest.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>

#include <algorithm>
#include <array>
#include <set>

#include "formfinding/mesh/weighted_triangulation.h"
#include "support/fixtures.h"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Regular = CGAL::Regular_triangulation_2<K>;

std::set<std::array<int, 3>> faceSet(const Eigen::MatrixX3i& F) {
  std::set<std::array<int, 3>> s;
  for (int f = 0; f < F.rows(); ++f) {
    std::array<int, 3> t = {F(f, 0), F(f, 1), F(f, 2)};
    std::sort(t.begin(), t.end());
    s.insert(t);
  }
  return s;
}

// A load concentrated around (0.3, 0.2) on a uniform base: large weights, so flips are needed.
Eigen::VectorXd peakedTargets(const ff::WeightedTriangulation& wt, const std::vector<bool>& fixed) {
  const Eigen::VectorXd a0 = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  Eigen::VectorXd rho(wt.numVertices());
  double free_rho = 0, free_area = 0;
  for (int v = 0; v < wt.numVertices(); ++v) {
    const double dx = wt.positions()(v, 0) - 0.3, dy = wt.positions()(v, 1) - 0.2;
    rho[v] = a0[v] * (1 + 6 * std::exp(-(dx * dx + dy * dy) / 0.04));
    if (!fixed[v]) {
      free_rho += rho[v];
      free_area += a0[v];
    }
  }
  return rho / (free_rho / free_area);  // H auto
}

TEST(EdgeFlips, ConvexPlanGivesCgalRegularTriangulation) {
  const ff::TriMesh plan = fftest::delaunayDisk(8);
  const ff::WeightedTriangulation wt(plan);
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const Eigen::VectorXd targets = peakedTargets(wt, fixed);
  // The plain Newton solution has negative dual lengths on this load: flips are needed.
  ff::CapacityOptions outside;
  outside.enforce_dual_metric = false;
  const ff::CapacityResult plain = ff::solveCapacityWeights(wt, targets, fixed, {}, outside);
  ASSERT_TRUE(plain.converged) << plain.message;
  ASSERT_LT(wt.dualLengths(plain.weights).minCoeff(), 0);

  const ff::EdgeFlipResult r = ff::solveWithEdgeFlips(plan, targets, fixed);
  ASSERT_TRUE(r.newton_converged) << r.message;
  ASSERT_TRUE(r.compression_only) << r.message;
  EXPECT_GT(r.flips, 0);
  EXPECT_LT(r.capacity.max_rel_area_error, 1e-10);
  const ff::WeightedTriangulation flipped(r.mesh);
  const Eigen::VectorXd ls = flipped.dualLengths(r.weights);
  for (int e = 0; e < flipped.numEdges(); ++e)  // boundary chords of two supports may stay negative
    if (!flipped.isBoundaryEdge()[e]) EXPECT_GE(ls[e], -1e-12) << "edge " << e;

  Regular rt;
  std::vector<Regular::Vertex_handle> handles;
  std::map<Regular::Vertex_handle, int> id;
  for (int v = 0; v < wt.numVertices(); ++v) {
    const auto h = rt.insert(Regular::Weighted_point(K::Point_2(wt.positions()(v, 0), wt.positions()(v, 1)), r.weights[v]));
    id[h] = v;
  }
  ASSERT_EQ(static_cast<int>(rt.number_of_vertices()), wt.numVertices()) << "CGAL hid a vertex";
  std::set<std::array<int, 3>> cgal;
  for (auto f = rt.finite_faces_begin(); f != rt.finite_faces_end(); ++f) {
    std::array<int, 3> t = {id.at(f->vertex(0)), id.at(f->vertex(1)), id.at(f->vertex(2))};
    std::sort(t.begin(), t.end());
    cgal.insert(t);
  }
  EXPECT_EQ(cgal, faceSet(flipped.faces()));
}

TEST(EdgeFlips, NonDelaunayPlanBecomesCompressionOnly) {
  const ff::TriMesh plan = fftest::obtuseWithHole();
  const ff::WeightedTriangulation wt(plan);
  const std::vector<bool> fixed = wt.isBoundaryVertex();
  const Eigen::VectorXd targets = wt.dualAreas(Eigen::VectorXd::Zero(wt.numVertices()));
  // Targets a*(0) are met by w = 0, which has negative dual lengths on this plan.
  ASSERT_LT(wt.dualLengths(Eigen::VectorXd::Zero(wt.numVertices())).minCoeff(), -1e-3);
  Eigen::VectorXd t = targets;
  for (int v = 0; v < t.size(); ++v) t[v] = fixed[v] ? 0 : std::abs(targets[v]) + 1e-3;
  const ff::EdgeFlipResult r = ff::solveWithEdgeFlips(plan, t, fixed);
  ASSERT_TRUE(r.newton_converged) << r.message;
  EXPECT_TRUE(r.compression_only) << r.message;
  EXPECT_GT(r.flips, 0);
  const ff::WeightedTriangulation flipped(r.mesh);
  const Eigen::VectorXd ls = flipped.dualLengths(r.weights);
  for (int e = 0; e < flipped.numEdges(); ++e)
    if (!fixed[flipped.edges()(e, 0)] || !fixed[flipped.edges()(e, 1)]) EXPECT_GE(ls[e], -1e-12);
  EXPECT_EQ(flipped.numVertices(), wt.numVertices());
  EXPECT_NEAR(flipped.area(), wt.area(), 1e-12);
}

TEST(EdgeFlips, LawsonFlipsWithZeroWeightsGiveDelaunay) {
  const ff::TriMesh plan = fftest::obtuseWithHole();
  ff::TriMesh mesh = plan;
  const Eigen::VectorXd w = Eigen::VectorXd::Zero(plan.n_vertices());
  const int flips = ff::flipNegativeEdges(mesh, w);
  EXPECT_GT(flips, 0);
  for (auto e : mesh.edges())
    if (!mesh.is_boundary(e)) EXPECT_GE(ff::edgeDualLength(mesh, e, w), -1e-12);
}

}  // namespace
