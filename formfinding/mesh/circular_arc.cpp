#include "formfinding/mesh/circular_arc.h"

#include <cmath>

namespace ff {

namespace {

struct Arc {
  Eigen::Vector2d centre;
  double radius, start, angle;  // counter-clockwise from start by angle
};

Arc arcOf(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag) {
  const double chord = (b - a).norm(), h = sag * chord;
  const Eigen::Vector2d mid = 0.5 * (a + b), dir = (b - a) / chord, right(dir.y(), -dir.x());
  Arc arc;
  arc.radius = (chord * chord / 4 + h * h) / (2 * h);
  arc.centre = mid - (arc.radius - h) * right;  // the apex mid + h * right is on the circle
  const Eigen::Vector2d from = a - arc.centre;
  arc.start = std::atan2(from.y(), from.x());
  arc.angle = 2 * std::atan2(chord / 2, arc.radius - h);  // bulging to the right: counter-clockwise
  return arc;
}

}  // namespace

Eigen::Vector2d pointOnArc(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag, double t) {
  const Arc arc = arcOf(a, b, sag);
  const double angle = arc.start + arc.angle * t;
  return arc.centre + arc.radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

double arcLength(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag) {
  const Arc arc = arcOf(a, b, sag);
  return arc.radius * arc.angle;
}

}  // namespace ff
