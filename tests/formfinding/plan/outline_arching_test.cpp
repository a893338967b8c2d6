// Arching an outline's free runs before meshing (formfinding/plan/outline_arching.h).
#include <gtest/gtest.h>

#include <cmath>

#include "formfinding/base/error.h"
#include "formfinding/plan/outline_arching.h"

namespace {

ff::Polygon2 square(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// Distance from p to the circle through a and b with the given sag bulging into a ccw outer polygon.
double offArc(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag) {
  const double chord = (b - a).norm(), h = sag * chord, r = (chord * chord / 4 + h * h) / (2 * h);
  const Eigen::Vector2d d = (b - a) / chord, left(-d.y(), d.x()), centre = 0.5 * (a + b) - (r - h) * left;
  return std::abs((p - centre).norm() - r);
}

TEST(OutlineArching, CornersOfASquareGiveFourInwardArcs) {
  for (const bool clockwise : {false, true}) {
    ff::Outline o{square(0, 0, 10, 10), {square(4, 4, 6, 6)}, {}};
    if (clockwise) std::reverse(o.outer.begin(), o.outer.end());
    ff::OutlineSupportParts s = ff::OutlineSupportParts::none(o);
    s.points[0].assign(4, true);  // the four corners; the hole is an opening
    const ff::ArchedOutline a = ff::archOutline(o, s, 0.1, 0.25);
    EXPECT_EQ(a.runs, 4);
    EXPECT_EQ(a.outline.holes[0], o.holes[0]);  // an opening keeps its shape
    EXPECT_LT(std::abs(ff::signedArea(a.outline.outer)), 100.0);  // the arcs bite into the square
    int corners = 0;
    for (size_t k = 0; k < a.outline.outer.size(); ++k) {
      const Eigen::Vector2d p = a.outline.outer[k];
      if (a.supported.points[0][k]) {
        ++corners;
        continue;
      }
      EXPECT_GT(p.x(), 0);  // inside the square: inward
      EXPECT_LT(p.x(), 10);
      EXPECT_GT(p.y(), 0);
      EXPECT_LT(p.y(), 10);
      EXPECT_FALSE(a.supported.segments[0][k]);
    }
    EXPECT_EQ(corners, 4);
    // The apex of the bottom arc is at sag * chord = 1 above the side.
    double lowest_middle = 1e9;
    for (const auto& p : a.outline.outer)
      if (std::abs(p.x() - 5) < 0.2) lowest_middle = std::min(lowest_middle, p.y());
    EXPECT_NEAR(lowest_middle, 1.0, 1e-3);
    const Eigen::Vector2d c0(0, 0), c1(10, 0);
    for (const auto& p : a.outline.outer)
      if (p.y() < 1.5 && p.x() > 1.5 && p.x() < 8.5) EXPECT_LE(offArc(p, c0, c1, 0.1), 1e-9);  // the bottom arc
  }
}

TEST(OutlineArching, SupportedSegmentsStayAndOnlyFreeRunsArch) {
  ff::Outline o{square(0, 0, 10, 4), {}, {}};
  ff::OutlineSupportParts s = ff::OutlineSupportParts::none(o);
  s.segments[0][0] = s.segments[0][2] = true;  // the two long sides (a barrel vault, free ends)
  const ff::ArchedOutline a = ff::archOutline(o, s, 0.2, 0.5);
  EXPECT_EQ(a.runs, 2);
  int supported_segments = 0;
  for (size_t k = 0; k < a.outline.outer.size(); ++k)
    if (a.supported.segments[0][k]) {
      ++supported_segments;
      const Eigen::Vector2d p = a.outline.outer[k], q = a.outline.outer[(k + 1) % a.outline.outer.size()];
      EXPECT_TRUE((p.y() == 0 && q.y() == 0) || (p.y() == 4 && q.y() == 4)) << p.transpose() << " " << q.transpose();
    }
  EXPECT_EQ(supported_segments, 2);
  for (const auto& p : a.outline.outer) EXPECT_GE(p.x(), 0);  // the ends arch inward, not out
}

TEST(OutlineArching, RefusesBadSagsAndArcsThatCross) {
  ff::Outline o{square(0, 0, 10, 10), {square(4, 0.5, 6, 2)}, {}};
  ff::OutlineSupportParts s = ff::OutlineSupportParts::none(o);
  s.points[0].assign(4, true);
  for (const double sag : {0.0, 0.5, -0.2}) EXPECT_THROW(ff::archOutline(o, s, sag, 0.5), ff::Error);
  try {
    ff::archOutline(o, s, 0.2, 0.25);  // the bottom arc (apex 2 m up) runs through the hole
    FAIL();
  } catch (const ff::Error& e) {
    EXPECT_NE(std::string(e.what()).find("the outline arched by free_edges.sag = 0.2"), std::string::npos) << e.what();
  }
}

}  // namespace
