#include "formfinding/plan/polygon_predicates.h"

#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

namespace ff {

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

K::Point_2 point(const Eigen::Vector2d& p) { return {p.x(), p.y()}; }

}  // namespace

PolygonSide sideOfPolygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  std::vector<K::Point_2> points;
  points.reserve(polygon.size());
  for (const auto& q : polygon) points.push_back(point(q));
  switch (CGAL::bounded_side_2(points.begin(), points.end(), point(p), K())) {
    case CGAL::ON_BOUNDED_SIDE: return PolygonSide::Inside;
    case CGAL::ON_BOUNDARY: return PolygonSide::OnBoundary;
    case CGAL::ON_UNBOUNDED_SIDE: break;
  }
  return PolygonSide::Outside;
}

bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  return CGAL::do_intersect(K::Segment_2(point(a), point(b)), K::Segment_2(point(c), point(d)));
}

bool foldsBack(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return CGAL::collinear(point(a), point(b), point(c)) && CGAL::angle(point(a), point(b), point(c)) == CGAL::ACUTE;
}

}  // namespace ff
