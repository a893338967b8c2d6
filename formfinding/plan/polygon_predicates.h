#pragma once
// Exact geometric predicates on plan polygons (CGAL's Exact_predicates_inexact_constructions_kernel):
// the answers are those of exact arithmetic on the given doubles, so points on or very near an
// edge are classified correctly. Polygons are closed implicitly (the last point joins the first).
#include <Eigen/Core>

#include "formfinding/plan/outline.h"

namespace ff {

enum class PolygonSide { Inside, OnBoundary, Outside };

// Where p lies relative to a simple polygon (either orientation, >= 3 points).
PolygonSide sideOfPolygon(const Polygon2& polygon, const Eigen::Vector2d& p);

// Whether the closed segments [a, b] and [c, d] share a point (touching counts); a, b distinct and
// c, d distinct.
bool segmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d);

// Whether the path a -> b -> c turns back at b: a, b, c collinear and a, c on the same side of b
// (the angle at b is 0).
bool foldsBack(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c);

}  // namespace ff
