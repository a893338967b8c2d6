#pragma once
// The two packing energies in residual form, and their Jacobians in the unknowns of the
// Gauss-Newton position step (sphere_packing.h):
//   de Goes (Eq. 29): r_f = sqrt(beta_f) (p_f - c_f(x, w)), 3 rows per face (incircle_energy.h);
//   Schiftner:        r_q = l_im + l_jk - l_mj - l_ki per interior quad q = (i, j, k, m) with faces
//                     ijk, jim: zero iff the incircles of the two faces touch the edge ij at one
//                     point (tangential quad); 1 row; units of length.
// The unknowns z: first the tangential coordinates of the vertices (surface_retraction.h: vertex v
// at x_v + h (z_a t1_v + z_b t2_v)), then (de Goes) the weights of all vertices but the first of
// each connected component (their weight is 0, which fixes w's constant per component).
// Blocks are scaled by sqrt(scale), so that sum |r|^2 is the normalised energy of PackingResult.
// With a FreeEdgeShape (free_edge_shape.h), its rows follow as blocks numBlocks() - shape rows ...
// numBlocks() - 1, unscaled (one row each).
// A degenerate face (zero area) or a zero-length quad edge has no residual: false is returned.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "formfinding/packing/free_edge_shape.h"
#include "formfinding/packing/incircle_energy.h"
#include "formfinding/packing/normal_equations_assembly.h"
#include "formfinding/packing/surface_retraction.h"

namespace ff {

// Schiftner's energy sum_q r_q^2 at X (#V x 3) and, if grad is given, its gradient (#V x 3,
// overwritten). A zero-length edge contributes no gradient.
double schiftnerEnergy(const MeshTopology& topology, const Eigen::MatrixX3d& X, Eigen::MatrixX3d* grad);
// r_q and dr_q/dx of its corners q[0..3]. False for a zero-length edge.
bool schiftnerResidual(const Eigen::MatrixX3d& X, const std::array<int, 4>& q, double& r,
                       std::array<Eigen::Vector3d, 4>& dr_dx);

// Where each vertex's unknowns sit in z.
struct PackingUnknowns {
  std::vector<VertexFreedom> freedom;  // #V
  std::vector<int> coordinate;         // #V: first tangential coordinate (2 Surface, 1 Curve, 0 Fixed)
  std::vector<int> weight;             // #V: index of the weight in z, or -1 (no weight unknown)
  int coordinates = 0;                 // number of tangential coordinates
  int size = 0;                        // coordinates + weights
};
// with_weights: de Goes (weights are unknowns); Schiftner has none.
PackingUnknowns packingUnknowns(const SurfaceRetraction& retraction, const MeshTopology& topology, bool with_weights);

// The residual blocks of one method at positions X with frames (T1, T2) (#V x 3 each) and weights
// w (#V, de Goes): block e is face e (de Goes, `energy` given) or interior quad e (Schiftner,
// `energy` null). h: the length unit of the tangential coordinates.
class PackingResiduals {
 public:
  // `shape` (may be null) must outlive this object.
  PackingResiduals(const MeshTopology& topology, const IncircleEnergy* energy, const PackingUnknowns& unknowns,
                   double h, double scale, const FreeEdgeShape* shape = nullptr);
  int numBlocks() const;
  // The unknowns of block e, in the order of its Jacobian columns (NormalEquationsAssembly).
  int blockUnknowns(int e, int* idx) const;
  bool block(int e, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
             const Eigen::VectorXd& w, ResidualBlock& out) const;

 private:
  bool incircleBlock(int f, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
                     const Eigen::VectorXd& w, ResidualBlock& out) const;
  bool schiftnerBlock(int e, const Eigen::MatrixX3d& X, const Eigen::MatrixX3d& T1, const Eigen::MatrixX3d& T2,
                      ResidualBlock& out) const;

  const MeshTopology& topo_;
  const IncircleEnergy* energy_;
  const PackingUnknowns& unknowns_;
  const FreeEdgeShape* shape_;
  int energy_blocks_;
  double h_;
  double sq_;  // sqrt(scale)
};

}  // namespace ff
