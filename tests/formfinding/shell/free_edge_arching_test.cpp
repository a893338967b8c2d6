// Arching free edges (formfinding/shell/free_edge_arching.h): chain vertices land on the arc through
// their end supports with the asked sag, in order; supports do not move; no triangle folds; the
// arched chains can be closed (free_chains.h: inward) where the straight ones could not; bad sags
// and folding are refused with their message.
#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/base/error.h"
#include "formfinding/mesh/circular_arc.h"
#include "formfinding/shell/free_edge_arching.h"
#include "formfinding/shell/supports.h"
#include "formfinding/weights/free_chains.h"
#include "tests/support/arched_plans.h"

namespace {

std::vector<bool> corners(const ff::TriMesh& plan, double side) {
  std::vector<bool> s(plan.n_vertices(), false);
  for (const auto& c : {Eigen::Vector2d(0, 0), Eigen::Vector2d(side, 0), Eigen::Vector2d(side, side), Eigen::Vector2d(0, side)})
    s[ff::nearestVertex(plan, c.x(), c.y())] = true;
  return s;
}

Eigen::Vector2d xy(const ff::TriMesh& m, int v) { return {m.point(ff::TriMesh::VertexHandle(v))[0], m.point(ff::TriMesh::VertexHandle(v))[1]}; }

TEST(FreeEdgeArching, PointOnArcHasTheAskedSagAndEnds) {
  const Eigen::Vector2d a(1, 2), b(7, 5);
  for (const double sag : {0.05, 0.2, 0.45}) {
    EXPECT_LE((ff::pointOnArc(a, b, sag, 0) - a).norm(), 1e-12);
    EXPECT_LE((ff::pointOnArc(a, b, sag, 1) - b).norm(), 1e-12);
    const Eigen::Vector2d apex = ff::pointOnArc(a, b, sag, 0.5), d = (b - a).normalized(), right(d.y(), -d.x());
    EXPECT_NEAR((apex - 0.5 * (a + b)).dot(right), sag * (b - a).norm(), 1e-12);
    // Equal arc length steps: equal chords between consecutive points.
    const double c1 = (ff::pointOnArc(a, b, sag, 0.25) - a).norm(), c2 = (ff::pointOnArc(a, b, sag, 0.5) - ff::pointOnArc(a, b, sag, 0.25)).norm();
    EXPECT_NEAR(c1, c2, 1e-12);
    // The length: many small chords add up to it.
    double sum = 0;
    for (int k = 0; k < 20000; ++k) sum += (ff::pointOnArc(a, b, sag, (k + 1) / 20000.0) - ff::pointOnArc(a, b, sag, k / 20000.0)).norm();
    EXPECT_NEAR(sum, ff::arcLength(a, b, sag), 1e-7 * sum);
  }
}

TEST(FreeEdgeArching, StraightFreeEdgesOfASquareOnItsCornersBecomeInwardArcs) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.0, 0.7);
  const std::vector<bool> support = corners(plan, 10);
  for (const auto& c : ff::findFreeChains(plan, support)) ASSERT_EQ(ff::chainShape(plan, c), ff::ChainShape::Straight);
  const double sag = 0.1;
  const ff::ArchedPlan arched = ff::archFreeEdges(plan, support, sag);
  EXPECT_EQ(arched.chains, 4);
  EXPECT_EQ(arched.plan.n_vertices(), plan.n_vertices());
  EXPECT_EQ(arched.plan.n_faces(), plan.n_faces());
  for (auto v : plan.vertices())
    if (support[v.idx()]) EXPECT_EQ(xy(arched.plan, v.idx()), xy(plan, v.idx()));
  for (const auto& c : ff::findFreeChains(arched.plan, support)) {
    EXPECT_EQ(ff::chainShape(arched.plan, c), ff::ChainShape::Inward);
    const Eigen::Vector2d a = xy(arched.plan, c.vertices.front()), b = xy(arched.plan, c.vertices.back());
    const double chord = (b - a).norm(), h = sag * chord, radius = (chord * chord / 4 + h * h) / (2 * h);
    const Eigen::Vector2d d = (b - a) / chord, right(d.y(), -d.x()), centre = 0.5 * (a + b) - (radius - h) * right;
    double previous = -1;
    for (int v : c.vertices) {
      EXPECT_NEAR((xy(arched.plan, v) - centre).norm(), radius, 1e-9 * radius) << "vertex " << v;
      const double t = (xy(arched.plan, v) - a).dot(d);  // order along the chord kept
      EXPECT_GT(t, previous);
      previous = t;
    }
  }
  EXPECT_NO_THROW(ff::closeFreeChains(arched.plan, support));
  EXPECT_GT(arched.max_move, 0.9 * sag * 10);
}

TEST(FreeEdgeArching, RefusesBadSagsFoldsAndPlansWithoutFreeEdges) {
  const ff::TriMesh plan = fftest::archedSquare(10, 0.0, 2.5);
  const std::vector<bool> support = corners(plan, 10);
  for (const double sag : {0.0, -0.1, 0.5, 0.7, std::nan("")}) {
    try {
      ff::archFreeEdges(plan, support, sag);
      FAIL() << "sag " << sag;
    } catch (const ff::Error& e) {
      EXPECT_NE(std::string(e.what()).find("must be in (0, 0.5)"), std::string::npos) << e.what();
    }
  }
  // A coarse plan (one row of triangles along each side) cannot take a deep arch.
  try {
    ff::archFreeEdges(plan, support, 0.45);
    FAIL() << "a 0.45 sag on a 2.5 m mesh did not fold";
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("folds triangle"), std::string::npos) << e.what();
  }
  std::vector<bool> all(plan.n_vertices(), false);
  for (auto v : plan.vertices()) all[v.idx()] = plan.is_boundary(v);
  EXPECT_THROW(ff::archFreeEdges(plan, all, 0.1), ff::Error);
}

}  // namespace
