#pragma once
// The circular arc through two plan points a and b that bulges by sag * |b - a| to the right of the
// direction a -> b (the free edges' arcs, issue 14: "sag" as a fraction of the chord, as designers
// know it from thrust-network tools). 0 < sag < 0.5 (0.5 is a half circle).
#include <Eigen/Core>

namespace ff {

// The point at fraction t in [0, 1] of the arc's length (t = 0: a, t = 1: b).
Eigen::Vector2d pointOnArc(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag, double t);
// The arc's length.
double arcLength(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag);

}  // namespace ff
