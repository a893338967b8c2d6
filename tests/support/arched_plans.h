#pragma once
// Plans with free edges for the free-chain tests (issue 14), meshed from outlines in code.
#include "formfinding/mesh/mesh.h"
#include "formfinding/plan/outline.h"
#include "formfinding/shell/shell_problem.h"

#include <vector>

namespace fftest {

// The points of a circular arc from a to b (a excluded, b excluded) bulging by `sag` (a length;
// > 0 to the left of a->b, < 0 to the right), one every <= `spacing` of arc length.
ff::Polygon2 arcPoints(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sag, double spacing);

// The square [0, side]^2 whose four sides arch inward by sag_fraction * side (0: straight,
// < 0: outward), meshed with edges <= max_edge. Its corners are vertices 0..3 (outline order).
ff::TriMesh archedSquare(double side, double sag_fraction, double max_edge);

// A disk of radius r with a concentric circular hole of radius r_hole (an oculus), 2 pi r / max_edge
// outline points on each circle, meshed with edges <= max_edge, every boundary vertex exactly on
// its circle. Outer circle first in vertex order.
ff::TriMesh diskWithOculus(double r, double r_hole, double max_edge);

// The free-edge tests' problem: the plan, the given supports at height 0, uniform load 1 per area
// (ff::uniformVertexLoads), the ShellProblem defaults otherwise (newton, H auto).
ff::ShellProblem uniformProblemOn(const ff::TriMesh& plan, const std::vector<bool>& support);

}  // namespace fftest
