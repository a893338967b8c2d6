#pragma once
// The files of `formfind operators` and `formfind capacity` (issue 2), for scripts and for
// independent checks of the weighted-triangulation operators:
//   DIR/laplacian.mtx  Delta^w, MatrixMarket "coordinate real general", every stored entry
//                      (both triangles and the diagonal), 1-based, in the mesh's vertex order
//   DIR/vertices.csv   id,weight,dual_area
//   DIR/edges.csv      i,j,dual_length,star   (0-based, i < j, every edge once)
// The three files are written all or nothing (AtomicFileSet); values with 17 significant digits.
#include <Eigen/Core>
#include <string>

#include "formfinding/mesh/weighted_triangulation.h"

namespace ff {

class AtomicFileSet;

void writeOperatorFiles(const std::string& dir, const WeightedTriangulation& wt, const Eigen::VectorXd& weights);
// Stages the three files in `files` (the caller adds its own and commits them together).
void writeOperatorFiles(AtomicFileSet& files, const std::string& dir, const WeightedTriangulation& wt,
                        const Eigen::VectorXd& weights);

}  // namespace ff
