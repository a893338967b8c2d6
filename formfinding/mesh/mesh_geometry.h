#pragma once
// Small triangle geometry shared by every layer: face normals, areas, corner angles, vertex
// normals. Each quantity is computed here once, in one arithmetic order, so the same inputs give
// bitwise the same results wherever they are used.
//
// A triangle (a, b, c) is counter-clockwise about its normal. V is #V x 3 positions, F is #F x 3
// vertex indices (rows of V); indices are not checked.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ff {

// (b - a) x (c - a): the face normal scaled by twice the area (zero for a degenerate triangle).
inline Eigen::Vector3d triangleNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return (b - a).cross(c - a);
}

// The unit normal; the zero vector for a degenerate triangle.
inline Eigen::Vector3d unitTriangleNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c) {
  return triangleNormal(a, b, c).normalized();
}

// Twice the (3D) area, |(b - a) x (c - a)| >= 0.
inline double twiceTriangleArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return triangleNormal(a, b, c).norm();
}

// The (3D) area, 0.5 |(b - a) x (c - a)| >= 0.
inline double triangleArea(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  return 0.5 * twiceTriangleArea(a, b, c);
}

// The angle between u and v in radians, in [0, pi]: atan2(|u x v|, u . v) (accurate for small and
// nearly flat angles, unlike acos). 0 when u or v is zero.
inline double vectorAngle(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// triangleNormal of face f of (V, F).
inline Eigen::Vector3d faceNormal(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, Eigen::Index f) {
  return triangleNormal(V.row(F(f, 0)), V.row(F(f, 1)), V.row(F(f, 2)));
}

// #F areas (3D).
Eigen::VectorXd faceAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// The smallest corner angle of all faces, in degrees (180 for no faces).
double minimumAngleDegrees(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

// #V x 3 unit vertex normals, each the angle-weighted sum of the unit normals of the vertex's faces
// (degenerate faces skipped). Throws ff::Error naming the first vertex whose sum is (nearly) zero:
// unused, or its faces fold back onto each other.
Eigen::MatrixX3d vertexNormals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

}  // namespace ff
