#pragma once
// A plan outline: one outer polygon and any number of holes, in the xy plane (plan units).
//
// Files:
//   JSON  {"outer": [[x, y], ...], "holes": [[[x, y], ...], ...], "points": [[x, y], ...]}
//         ("holes", "points" optional); a polygon is closed implicitly (a repeated first point at
//         the end is dropped). "points" are interior points the mesh must have as vertices
//         (pillars, point loads).
//   DXF   closed LWPOLYLINE / POLYLINE and CIRCLE entities (read with dxflib). Bulges (arc
//         segments) become points every <= 5 degrees of arc, circles 72-gons. The polygon with the
//         largest area is the outer boundary, every other one a hole. Open polylines are an error
//         (close them in the CAD tool); LINE/ARC/SPLINE entities are ignored.
// Orientation of the input does not matter: readOutline/validateOutline leave it as given and
// the mesher orients by itself.
//
// Failure behaviour: validateOutline throws ff::Error for a polygon with fewer than 3 points,
// non-finite coordinates, repeated consecutive points, zero area, a self-intersecting polygon
// (naming the two segments: "outer: segment 2 (p2-p3) crosses segment 5 (p5-p6)"), polygons
// that cross or touch each other, a hole that is not inside the outer polygon, or a hole inside
// another hole, or a point that is not strictly inside the domain or repeats another point.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace ff {

using Polygon2 = std::vector<Eigen::Vector2d>;

struct Outline {
  Polygon2 outer;
  std::vector<Polygon2> holes;
  std::vector<Eigen::Vector2d> points;  // interior points that become mesh vertices
};

// Reads .json or .dxf (by extension, case-insensitive) and validates. Throws ff::Error naming
// the file for a missing/unreadable/malformed file.
Outline readOutline(const std::string& path);
// Parses the JSON form (does not validate); `what` names the source in messages.
Outline outlineFromJson(const nlohmann::json& json, const std::string& what);
nlohmann::json toJson(const Outline& outline);

// Signed area (> 0 counter-clockwise) of a closed polygon.
double signedArea(const Polygon2& polygon);
// Area of the domain: |outer| - sum |holes|.
double outlineArea(const Outline& outline);
// See the failure behaviour above. Crossings, touching and containment use exact predicates
// (polygon_predicates.h). O(n log n) typical (sweep over x-sorted segments).
void validateOutline(const Outline& outline, const std::string& what = "outline");

}  // namespace ff
