#include "formfinding/packing/face_orientation.h"

#include "formfinding/mesh/mesh_geometry.h"

namespace ff {

void unitFaceNormals(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, Eigen::MatrixX3d& normals) {
  normals.resize(F.rows(), 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) normals.row(f) = faceNormal(X, F, f).normalized().transpose();
}

double referenceOrientation(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& N) {
  double orientation = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    orientation += faceNormal(X, F, f).dot((N.row(F(f, 0)) + N.row(F(f, 1)) + N.row(F(f, 2))).transpose());
  return orientation >= 0 ? 1.0 : -1.0;
}

FoldBarrier::FoldBarrier(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& N, double sign)
    : guarded_(F.rows(), 0), normal_(F.rows(), 3), sign_(sign) {
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    normal_.row(f) = N.row(F(f, 0)) + N.row(F(f, 1)) + N.row(F(f, 2));
    guarded_[f] = normal_.row(f).squaredNorm() > 0 && sign_ * faceNormal(X, F, f).dot(normal_.row(f).transpose()) > 0;
  }
}

}  // namespace ff
