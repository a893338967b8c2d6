#pragma once
// A triangle soup: the raw arrays of a mesh file before any check. #V x 3 positions and #F x 3
// 0-based vertex indices, in file order (vertex i and face f of the file are row i and row f).
#include <Eigen/Core>

namespace ff {

// What a reader does with a face of more than 3 vertices: refuse it (a plan must be a
// triangulation), or split it into the fan (c0, c_i, c_i+1), i = 1 .. n-2 (a target surface: a
// quad mesh from a modelling program; the fan of a non-planar quad is one of its two splits).
enum class Polygons { Refuse, Fan };

struct TriangleSoup {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

}  // namespace ff
