#pragma once
// The tangency error of a triangle mesh as an incircle / sphere packing, from the mesh alone (no
// weights): at each corner i of face ijk the tangent length t_i = s_ijk - l_jk (s = half
// perimeter) is the distance from x_i to where the incircle touches the two sides at i. Adjacent
// incircles touch iff every vertex has the same t over all its corners; then the vertex's sphere
// has radius r_i = t_i and l_ij = r_i + r_j (DESIGN.md, §6.3).
//   spread_i = (max_corners t_i - min_corners t_i) / mean edge length   (dimensionless)
//   max = max_i spread_i,  rms = sqrt(mean_i spread_i^2),  radius_i = mean over corners of t_i
// An exact packing has spread 0 everywhere; the measure is invariant under scaling and rigid motion.
#include <Eigen/Core>

#include "formfinding/mesh/mesh.h"

namespace ff {

struct TangencyMeasure {
  Eigen::VectorXd spread;  // #V, dimensionless (0 for vertices in no face)
  Eigen::VectorXd radius;  // #V, length: mean corner tangent length
  double max = 0;
  double rms = 0;
  double mean_edge_length = 0;
};

// X: #V x 3, F: #F x 3 (any orientation).
TangencyMeasure measureTangency(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F);
TangencyMeasure measureTangency(const TriMesh& mesh);

// The incircle of every face (#F rows; X: #V x 3, F: #F x 3): with a, b, c the lengths of the
// sides opposite corners x_i, x_j, x_k, centre = (a x_i + b x_j + c x_k) / (a + b + c) (the
// incentre), radius = 2 area / perimeter (length), normal = the unit normal of the corner order,
// (x_j - x_i) x (x_k - x_i) normalised. The circle touches side jk at distance t_j = s - b from
// x_j (s = half perimeter), as tangency.h's t. A degenerate face (zero area, or coordinates that
// are not finite) gets radius 0, normal (0, 0, 0) and the mean of its corners as centre.
struct Incircles {
  Eigen::MatrixX3d centre;
  Eigen::VectorXd radius;
  Eigen::MatrixX3d normal;
};
Incircles faceIncircles(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F);

}  // namespace ff
