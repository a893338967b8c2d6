#pragma once
// Well-centred meshes (de Goes et al. 2014, §6.2): minimise S_b (Eq. 27a: dual vertices at the
// triangle barycentres) over positions and weights, with the vertices kept on a reference surface
// and boundary vertices sliding along its boundary curves. The same machinery as the packing
// (sphere_packing.h) with barycentres in place of incentres: the weight step is Eq. 28, the
// position step L-BFGS with the weights re-solved at every evaluation.
// S_b cannot vanish in general (2 conditions per face, about 3 unknowns per vertex): the result is
// judged by the number of dual vertices left outside their triangles.
#include <Eigen/Core>

#include "formfinding/packing/sphere_packing.h"

namespace ff {

// Number of faces whose dual vertex c_f(w) (Eq. 6) lies outside the closed triangle
// (a barycentric coordinate below -1e-12). X: #V x 3, F: #F x 3, w: #V.
int countOffCenteredFaces(const Eigen::MatrixX3d& X, const Eigen::MatrixX3i& F, const Eigen::VectorXd& w);

struct WellCenteringResult {
  PackingResult optimization;      // mesh, weights, iterations, energy (S_b / (h^2 mean area)), ...
  int outside_circumcentric = 0;   // input mesh, w = 0 (circumcentres)
  int outside_weights_only = 0;    // input mesh, optimal weights only (the paper's Fig. 5 left)
  int outside_after = 0;           // result mesh with its optimal weights
};

// options.center is forced to Barycenter and the method to DeGoes; tolerance is the relative
// energy change between outer iterations that counts as converged. Throws like packMesh.
WellCenteringResult wellCenterMesh(const TriMesh& mesh, const TriMesh& reference, PackingOptions options = {},
                                   const PackingProgress& progress = {});

}  // namespace ff
