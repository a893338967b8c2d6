#pragma once
// Triangles of a planar polygon in 3D (a block face: convex, or a non-convex support cut), by ear
// clipping in the polygon's own plane (the plane of its Newell normal). The polygon is a simple
// loop of >= 3 points (consecutive points distinct); the triangles keep its orientation and index
// into the loop. Collinear points are allowed. A polygon that is not simple gives some
// triangulation of its area (never throws); a loop with no area gives a fan.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace ff {

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector3d>& loop);

// The Newell normal of a closed loop: its direction is the loop's normal (right-hand rule), its
// length twice the enclosed area (exact for a planar loop, convex or not).
Eigen::Vector3d newellNormal(const std::vector<Eigen::Vector3d>& loop);

}  // namespace ff
