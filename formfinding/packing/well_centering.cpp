#include "formfinding/packing/well_centering.h"

#include <Eigen/Dense>

#include "formfinding/mesh/mesh_geometry.h"
#include "formfinding/packing/incircle_energy.h"
#include "formfinding/packing/weighted_circumcenter.h"

namespace ff {

int countOffCenteredFaces(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::VectorXd& w) {
  int outside = 0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int i = F(f, 0), j = F(f, 1), k = F(f, 2);
    const Eigen::Vector3d xi = X.row(i), a = X.row(j).transpose() - xi, b = X.row(k).transpose() - xi;
    const Eigen::Vector3d N = a.cross(b);
    const double nn = N.squaredNorm();
    const Eigen::Vector3d u = weightedCircumcenterOffset(a, b, N, nn, w[i], w[j], w[k]);  // c - x_i, in the plane
    // u = lj a + lk b: u x b = lj N and a x u = lk N.
    const double lj = u.cross(b).dot(N) / nn;
    const double lk = a.cross(u).dot(N) / nn;
    const double li = 1 - lj - lk;
    if (li < -1e-12 || lj < -1e-12 || lk < -1e-12) ++outside;
  }
  return outside;
}

WellCenteringResult wellCenterMesh(const TriMesh& mesh, const TriMesh& reference, PackingOptions options,
                                   const PackingProgress& progress) {
  options.center = TriangleCenter::Barycenter;
  options.method = PackingMethod::DeGoes;
  options.validate();
  WellCenteringResult r;
  const Eigen::MatrixX3d X0 = vertexMatrix(mesh);
  const Eigen::MatrixX3i F = faceMatrix(mesh);
  r.optimization = packMesh(mesh, reference, options, progress);  // validates the input first
  r.outside_circumcentric = countOffCenteredFaces(X0, F, Eigen::VectorXd::Zero(X0.rows()));
  {
    const MeshTopology topo = MeshTopology::fromMesh(mesh);
    Eigen::VectorXd beta;
    if (options.weighting == TriangleWeighting::Uniform) beta = Eigen::VectorXd::Ones(1);
    if (options.weighting == TriangleWeighting::Fixed) beta = faceAreas(X0, F);
    const IncircleEnergy energy(topo, TriangleCenter::Barycenter, options.weighting, beta);
    OptimalWeights solver(energy);
    r.outside_weights_only = countOffCenteredFaces(X0, F, solver.solve(X0));
  }
  r.outside_after = countOffCenteredFaces(vertexMatrix(r.optimization.mesh), F, r.optimization.weights);
  return r;
}

}  // namespace ff
