#pragma once
// A triangle soup: the raw arrays of a mesh file before any check. #V x 3 positions and #F x 3
// 0-based vertex indices, in file order (vertex i and face f of the file are row i and row f).
#include <Eigen/Core>

namespace ff {

struct TriangleSoup {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
};

}  // namespace ff
