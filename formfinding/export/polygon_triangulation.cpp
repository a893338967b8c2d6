#include "formfinding/export/polygon_triangulation.h"

#include <cmath>

#include <Eigen/Geometry>

namespace ff {

Eigen::Vector3d newellNormal(const std::vector<Eigen::Vector3d>& loop) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  if (loop.empty()) return n;
  const Eigen::Vector3d o = loop[0];
  for (size_t k = 1; k + 1 < loop.size(); ++k) n += (loop[k] - o).cross(loop[k + 1] - o);
  return n;
}

namespace {

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool inTriangle(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return cross2(b - a, p - a) >= 0 && cross2(c - b, p - b) >= 0 && cross2(a - c, p - c) >= 0;
}

}  // namespace

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Eigen::Vector3d>& loop) {
  std::vector<std::array<int, 3>> out;
  const int n = static_cast<int>(loop.size());
  if (n < 3) return out;
  const Eigen::Vector3d normal = newellNormal(loop);
  if (!(normal.norm() > 0)) {
    for (int k = 1; k + 1 < n; ++k) out.push_back({0, k, k + 1});
    return out;
  }
  // Coordinates in the plane, oriented so the loop is counter-clockwise.
  const Eigen::Vector3d z = normal.normalized();
  const Eigen::Vector3d x = (std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY()).cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  std::vector<Eigen::Vector2d> p(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) p[k] = {(loop[k] - loop[0]).dot(x), (loop[k] - loop[0]).dot(y)};
  std::vector<int> left(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) left[k] = k;
  while (left.size() > 3) {
    const int m = static_cast<int>(left.size());
    int ear = -1;
    for (int k = 0; k < m && ear < 0; ++k) {
      const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (!(cross2(p[b] - p[a], p[c] - p[b]) > 0)) continue;  // reflex or flat corner
      bool empty = true;
      for (int q : left)
        if (q != a && q != b && q != c && inTriangle(p[q], p[a], p[b], p[c]) &&
            (p[q] - p[a]).norm() > 0 && (p[q] - p[b]).norm() > 0 && (p[q] - p[c]).norm() > 0) {
          empty = false;
          break;
        }
      if (empty) ear = k;
    }
    if (ear < 0) {
      // Only flat corners are left (collinear points) or the loop is not simple: cut any convex
      // or flat corner so that the area is still covered.
      for (int k = 0; k < m && ear < 0; ++k) {
        const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
        if (cross2(p[b] - p[a], p[c] - p[b]) >= 0) ear = k;
      }
      if (ear < 0) ear = 0;
    }
    const int a = left[(ear + m - 1) % m], b = left[ear], c = left[(ear + 1) % m];
    if (std::abs(cross2(p[b] - p[a], p[c] - p[a])) > 0) out.push_back({a, b, c});
    left.erase(left.begin() + ear);
  }
  if (std::abs(cross2(p[left[1]] - p[left[0]], p[left[2]] - p[left[0]])) > 0 || out.empty())
    out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace ff
