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

}  // namespace ff
