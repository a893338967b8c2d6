#pragma once
// Face orientation during a packing (sphere_packing.h): the sign that relates the mesh's
// orientation to the reference's, and the fold barrier of a Gauss-Newton round. Face normals are
// mesh_geometry.h's faceNormal ((b - a) x (c - a)). X: #V x 3, F: #F x 3.
#include <Eigen/Core>
#include <vector>

namespace ff {

// Unit normals of all faces (#F x 3; zero rows for degenerate faces).
void unitFaceNormals(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, Eigen::MatrixX3d& normals);
// +1 when the faces are oriented like the reference, -1 when opposite: the sign of
// sum_f n_f . (N_a + N_b + N_c), N: reference normals at the vertices (#V x 3).
double referenceOrientation(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& N);

// Faces oriented like the reference at their corners when a round starts must stay so: face f is
// guarded when the sum of its corners' reference normals (N rows, 0 at vertices without one) is
// non-zero and sign * n_f . that sum > 0 at X.
class FoldBarrier {
 public:
  FoldBarrier() = default;
  FoldBarrier(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& N, double sign);
  // False when face f (raw normal n) is guarded and has turned against the reference.
  bool holds(Eigen::Index f, const Eigen::Vector3d& n) const {
    return !guarded_[f] || sign_ * n.dot(normal_.row(f).transpose()) > 0;
  }

 private:
  std::vector<char> guarded_;
  Eigen::MatrixX3d normal_;
  double sign_ = 1;
};

}  // namespace ff
