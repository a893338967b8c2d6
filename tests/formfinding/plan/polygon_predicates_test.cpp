// Exact plan predicates (polygon_predicates.h): points and segments exactly on edges, where a
// floating-point test may answer either way.
#include "formfinding/plan/polygon_predicates.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "formfinding/base/error.h"

namespace {

using ff::PolygonSide;
using V2 = Eigen::Vector2d;

TEST(PolygonPredicates, SideOfPolygonInsideOnBoundaryOutside) {
  const ff::Polygon2 square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(ff::sideOfPolygon(square, V2(0.5, 0.5)), PolygonSide::Inside);
  EXPECT_EQ(ff::sideOfPolygon(square, V2(0.5, 0)), PolygonSide::OnBoundary);
  EXPECT_EQ(ff::sideOfPolygon(square, V2(1, 1)), PolygonSide::OnBoundary);
  EXPECT_EQ(ff::sideOfPolygon(square, V2(1.5, 0.5)), PolygonSide::Outside);
  EXPECT_EQ(ff::sideOfPolygon(square, V2(-1e-300, 0.5)), PolygonSide::Outside);
  // Either orientation.
  const ff::Polygon2 clockwise(square.rbegin(), square.rend());
  EXPECT_EQ(ff::sideOfPolygon(clockwise, V2(0.5, 0.5)), PolygonSide::Inside);
  EXPECT_EQ(ff::sideOfPolygon(clockwise, V2(0, 0.25)), PolygonSide::OnBoundary);
}

TEST(PolygonPredicates, PointsOnASlantedEdgeAreOnTheBoundaryExactly) {
  // The edge (0,0)-(3,1) holds (1.5, 0.5) exactly; (1.5, 0.5 +- 1 ulp) are off it.
  const ff::Polygon2 triangle{{0, 0}, {3, 1}, {0, 1}};
  EXPECT_EQ(ff::sideOfPolygon(triangle, V2(1.5, 0.5)), PolygonSide::OnBoundary);
  EXPECT_EQ(ff::sideOfPolygon(triangle, V2(1.5, std::nextafter(0.5, 1.0))), PolygonSide::Inside);
  EXPECT_EQ(ff::sideOfPolygon(triangle, V2(1.5, std::nextafter(0.5, 0.0))), PolygonSide::Outside);
}

TEST(PolygonPredicates, ClosedSegmentsIntersect) {
  EXPECT_TRUE(ff::segmentsIntersect(V2(0, 0), V2(2, 2), V2(0, 2), V2(2, 0)));        // crossing
  EXPECT_TRUE(ff::segmentsIntersect(V2(0, 0), V2(1, 0), V2(1, 0), V2(2, 5)));        // shared end point
  EXPECT_TRUE(ff::segmentsIntersect(V2(0, 0), V2(2, 0), V2(1, 0), V2(1, 3)));        // T junction
  EXPECT_TRUE(ff::segmentsIntersect(V2(0, 0), V2(2, 0), V2(1, 0), V2(3, 0)));        // collinear overlap
  EXPECT_FALSE(ff::segmentsIntersect(V2(0, 0), V2(1, 0), V2(2, 0), V2(3, 0)));       // collinear apart
  EXPECT_FALSE(ff::segmentsIntersect(V2(0, 0), V2(1, 0), V2(0, 1), V2(1, 1)));       // parallel
  EXPECT_TRUE(ff::segmentsIntersect(V2(0, 0), V2(3, 1), V2(1.5, 0.5), V2(1.5, 2)));  // touches a slanted edge
  EXPECT_FALSE(ff::segmentsIntersect(V2(0, 0), V2(3, 1), V2(1.5, std::nextafter(0.5, 1.0)), V2(1.5, 2)));
}

TEST(PolygonPredicates, FoldsBackOnlyWhenThePathReturnsAlongItself) {
  EXPECT_TRUE(ff::foldsBack(V2(0, 0), V2(1, 0), V2(0.5, 0)));
  EXPECT_TRUE(ff::foldsBack(V2(0, 0), V2(1, 0), V2(-2, 0)));
  EXPECT_FALSE(ff::foldsBack(V2(0, 0), V2(1, 0), V2(2, 0)));  // straight on
  EXPECT_FALSE(ff::foldsBack(V2(0, 0), V2(1, 0), V2(1, 1)));  // a turn
  EXPECT_FALSE(ff::foldsBack(V2(0, 0), V2(3, 1), V2(1.5, std::nextafter(0.5, 1.0))));
  EXPECT_TRUE(ff::foldsBack(V2(0, 0), V2(3, 1), V2(1.5, 0.5)));
}

// validateOutline decides touching and containment with these predicates: a hole corner exactly on
// a slanted outer edge touches it, one ulp inside does not.
TEST(PolygonPredicates, OutlineValidationSeesExactTouching) {
  auto error = [](const ff::Outline& o) {
    try {
      ff::validateOutline(o, "plan");
    } catch (const ff::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const ff::Polygon2 outer{{0, 0}, {3, 1}, {0, 1}};
  const double above = std::nextafter(0.5, 1.0);
  const ff::Outline touching{outer, {{{1.5, 0.5}, {1.0, 0.8}, {0.5, 0.8}}}, {}};
  EXPECT_NE(error(touching).find("plan: outer segment 0 (points 0-1, (0, 0)-(3, 1)) crosses or touches hole 0"),
            std::string::npos)
      << error(touching);
  const ff::Outline inside{outer, {{{1.5, above}, {1.0, 0.8}, {0.5, 0.8}}}, {}};
  EXPECT_EQ(error(inside), "");
  const ff::Outline on_edge{outer, {}, {{1.5, 0.5}}};
  EXPECT_NE(error(on_edge).find("points[0] (1.5, 0.5) is not strictly inside the plan"), std::string::npos)
      << error(on_edge);
  const ff::Outline just_in{outer, {}, {{1.5, above}}};
  EXPECT_EQ(error(just_in), "");
}

}  // namespace
